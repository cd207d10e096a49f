// The commands of a dataset against the robots' motion (see dataset_evidence.h).
#include "dataset_evidence.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "kickscope/core/text.h"

namespace kickscope::pipeline {

namespace {

struct Pose {
  double t_s;
  Vec2 pos_m;
  double theta_rad;
};
struct Command {
  double t_s;
  uint32_t id;
  Vec2 vel;  ///< as given (frame unknown)
};

/// Samples fewer than this decide nothing; a correlation or RMSE must differ by this factor to decide.
constexpr size_t kMinSamples = 200;
constexpr double kClearRatio = 1.3;
constexpr double kHalfWindowS = 0.05;  ///< vision velocity: central difference over +-50 ms
constexpr double kMinSpeedMps = 0.2;   ///< commands of a robot asked to move
constexpr std::array<double, 6> kLagsS{0.0, 0.05, 0.1, 0.15, 0.2, 0.3};

/// The robot's field velocity and heading at `t` from its poses, unless vision lost it around then.
std::optional<std::pair<Vec2, double>> vision_at(const std::vector<Pose>& poses, double t) {
  const auto at = [&](double when) -> const Pose* {
    auto it = std::lower_bound(poses.begin(), poses.end(), when, [](const Pose& p, double v) { return p.t_s < v; });
    if (it == poses.end()) return nullptr;
    if (it != poses.begin() && std::abs(std::prev(it)->t_s - when) < std::abs(it->t_s - when)) --it;
    return std::abs(it->t_s - when) <= 0.03 ? &*it : nullptr;
  };
  const Pose* a = at(t - kHalfWindowS);
  const Pose* b = at(t + kHalfWindowS);
  if (a == nullptr || b == nullptr || b->t_s - a->t_s < 0.05) return std::nullopt;
  return std::pair{(b->pos_m - a->pos_m) / (b->t_s - a->t_s), b->theta_rad};
}

double correlation(const std::vector<std::pair<double, double>>& xy) {
  if (xy.size() < 2) return 0.0;
  double mx = 0, my = 0;
  for (auto [x, y] : xy) mx += x, my += y;
  mx /= static_cast<double>(xy.size());
  my /= static_cast<double>(xy.size());
  double sxy = 0, sxx = 0, syy = 0;
  for (auto [x, y] : xy) {
    sxy += (x - mx) * (y - my);
    sxx += (x - mx) * (x - mx);
    syy += (y - my) * (y - my);
  }
  return sxx > 0 && syy > 0 ? sxy / std::sqrt(sxx * syy) : 0.0;
}

std::string fixed(double v, int digits) {
  return format_text("%.*f", digits, v);
}

}  // namespace

CommandEvidence examine_commands(const csv::DatasetSpec& spec, double seconds) {
  CommandEvidence e;
  e.ally = spec.ally;
  e.frame = spec.command_frame;
  csv::DatasetSpec raw = spec;
  raw.command_frame = csv::CommandFrame::kRobot;  // the values as given
  auto reader = csv::DatasetReader::open(raw);
  if (!reader) return e;
  std::map<std::pair<TeamColor, uint32_t>, std::vector<Pose>> poses;
  std::vector<Command> commands;
  double covered = 0.0, stretch_start = -1.0, last_t = -1.0;
  csv::DatasetRecord r;
  while (reader->next(r)) {
    if (r.kind == csv::DatasetRecord::Kind::kGap) {
      covered += last_t - stretch_start;
      stretch_start = -1.0;
      if (covered >= seconds) break;
      continue;
    }
    if (stretch_start < 0) stretch_start = r.t_s;
    last_t = r.t_s;
    if (r.kind == csv::DatasetRecord::Kind::kDetection) {
      for (const auto& d : r.frame.robots) {
        if (!d.id || !d.orientation_rad) continue;
        auto& p = poses[{d.team, *d.id}];
        if (p.empty() || r.t_s > p.back().t_s) p.push_back({r.t_s, d.pos_m, *d.orientation_rad});
      }
    } else if (r.kind == csv::DatasetRecord::Kind::kCommand) {
      const Vec2 v(r.command.vel_local.x(), r.command.vel_local.y());
      if (v.norm() >= kMinSpeedMps) commands.push_back({r.t_s, r.command.robot_id, v});
    }
    if (covered + (last_t - stretch_start) >= seconds) break;
  }
  // Which colour: the commanded speed against the seen speed of the same id, at the lag that fits best.
  double best_corr = -2.0;
  for (double lag : kLagsS) {
    std::array<double, 2> corr{};
    size_t used = 0;
    for (TeamColor c : {TeamColor::kYellow, TeamColor::kBlue}) {
      std::vector<std::pair<double, double>> xy;
      for (const auto& cmd : commands) {
        const auto p = poses.find({c, cmd.id});
        if (p == poses.end()) continue;
        if (auto v = vision_at(p->second, cmd.t_s + lag)) xy.push_back({cmd.vel.norm(), v->first.norm()});
      }
      corr[c == TeamColor::kYellow ? 0 : 1] = correlation(xy);
      used = std::max(used, xy.size());
    }
    if (std::max(corr[0], corr[1]) > best_corr) {
      best_corr = std::max(corr[0], corr[1]);
      e.lag_s = lag;
      e.speed_corr_yellow = corr[0];
      e.speed_corr_blue = corr[1];
      e.commands = used;
    }
  }
  const double hi = std::max(e.speed_corr_yellow, e.speed_corr_blue);
  const double lo = std::max(0.01, std::min(e.speed_corr_yellow, e.speed_corr_blue));
  const bool colour_clear = e.commands >= kMinSamples && hi > 0.3 && hi / lo >= kClearRatio;
  if (colour_clear && spec.ally_from_data) {
    e.ally = e.speed_corr_yellow > e.speed_corr_blue ? TeamColor::kYellow : TeamColor::kBlue;
  }
  // Which frame, for the ally's robots at that lag.
  double se_robot = 0.0, se_field = 0.0;
  size_t n = 0;
  for (const auto& cmd : commands) {
    const auto p = poses.find({e.ally, cmd.id});
    if (p == poses.end()) continue;
    const auto v = vision_at(p->second, cmd.t_s + e.lag_s);
    if (!v) continue;
    const double c = std::cos(v->second), s = std::sin(v->second);
    const Vec2 rotated(c * cmd.vel.x() - s * cmd.vel.y(), s * cmd.vel.x() + c * cmd.vel.y());
    se_robot += (rotated - v->first).squaredNorm();
    se_field += (cmd.vel - v->first).squaredNorm();
    ++n;
  }
  if (n > 0) {
    e.rmse_robot_mps = std::sqrt(se_robot / static_cast<double>(n));
    e.rmse_field_mps = std::sqrt(se_field / static_cast<double>(n));
  }
  const double a = std::max(e.rmse_robot_mps, e.rmse_field_mps), b = std::min(e.rmse_robot_mps, e.rmse_field_mps);
  const bool frame_clear = n >= kMinSamples && b > 0 && a / b >= kClearRatio;
  if (frame_clear && spec.frame_from_data) {
    e.frame = e.rmse_robot_mps < e.rmse_field_mps ? csv::CommandFrame::kRobot : csv::CommandFrame::kField;
  }
  e.decided = colour_clear && frame_clear;
  const std::string colour(to_string(e.ally));
  e.text = "commands for the " + colour + " robots" + (spec.ally_from_data ? "" : " (as the dataset file says)") +
           ", in the " + (e.frame == csv::CommandFrame::kRobot ? "robot" : "field") + " frame" +
           (spec.frame_from_data ? "" : " (as the dataset file says)") + ": over " + std::to_string(e.commands) +
           " commands of moving robots, " + fixed(e.lag_s * 1000.0, 0) +
           " ms before the motion, the commanded speed correlates " + fixed(e.speed_corr_yellow, 2) +
           " with the yellow robots' seen speed and " + fixed(e.speed_corr_blue, 2) +
           " with the blue ones'; read in the robot frame the commands differ from the " + colour +
           " robots' seen velocity by " + fixed(e.rmse_robot_mps, 2) + " m/s RMS, in the field frame by " +
           fixed(e.rmse_field_mps, 2) + " m/s" + (e.decided ? "" : " (too little evidence to decide: defaults kept)");
  return e;
}

}  // namespace kickscope::pipeline
