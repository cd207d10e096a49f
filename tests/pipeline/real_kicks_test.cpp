// Kicks and kickers on the shared real recording (RobôCIn vs TIGERs), measured against a truth built from the
// recording's own files: RobôCIn's kick commands for its kicks, a geometric heuristic for the opponents' and for
// RobôCIn's kicks no command covers (its set pieces). Prints the figures of the kick-detection goals and asserts
// today's levels as floors, so a regression fails.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "kickscope/importers/csv_dataset.h"
#include "support/run.h"
#include "support/sanitized.h"
#include "support/sql_rows.h"
#include "support/temp_dir.h"

namespace kickscope::pipeline::real_kicks {
namespace {

namespace fs = std::filesystem;

const fs::path kDataset = fs::path(KICKSCOPE_SHARED_DIR) / "data" / "real" / "robocin-div-a" / "robocin-vs-tigers";

// Truth thresholds, as the kick-detection issue defines them.
constexpr double kMinGainMps = 1.0;      // ball speed gained at the kick
constexpr double kMinLeaveMps = 1.0;     // ball speed after the kick
constexpr double kNearRobotM = 0.2;      // ball to the kicker's centre at the onset
constexpr double kCommandBeforeS = 0.5;  // a kick command in [t - 0.5 s, t + 0.02 s]
constexpr double kCommandAfterS = 0.02;
constexpr double kHeadingConeRad = 60.0 * M_PI / 180.0;  // ball leaving within 60 degrees of the heading
// Opponents' heuristic: ball at the robot's front, leaving along its heading, >= 0.3 m away 0.15-0.3 s later.
constexpr double kFrontConeRad = 45.0 * M_PI / 180.0;
constexpr double kAwayM = 0.3;
// Velocity fits over this span on each side of a candidate onset; samples needed per fit.
constexpr double kFitSpanS = 0.1;
constexpr size_t kMinFitSamples = 3;
// Where a span holds fewer samples, the fit takes the kMinFitSamples nearest ones within this span: a ball hidden
// under a dribbling robot (up to 0.6 s on the shared recording before the kick), a frame or two missed at the kick.
constexpr double kGapFitSpanS = 1.0;
// Candidates closer than this in time are one kick (the windows of the recording overlap).
constexpr double kSameKickS = 0.3;
// A reported kick matches a truth kick within this time.
constexpr double kMatchS = 0.15;

struct BallSample {
  double t_s;
  Vec2 pos_m;
};

struct RobotSample {
  double t_s;
  Vec2 pos_m;
  double heading_rad;
};

struct TruthKick {
  double t_s;
  TeamColor team;
  uint32_t robot_id;
  double gain_mps;
};

struct Recording {
  std::vector<BallSample> ball;
  std::map<std::pair<TeamColor, uint32_t>, std::vector<RobotSample>> robots;
  std::map<uint32_t, std::vector<double>> kick_commands;  // times of commands asking for a kick, per robot id
  std::vector<std::pair<double, Command>> referee;        // (time, command)
};

double angle_between(const Vec2& a, const Vec2& b) {
  const double n = a.norm() * b.norm();
  if (n <= 0.0) return M_PI;
  return std::acos(std::clamp(a.dot(b) / n, -1.0, 1.0));
}

// The ball as one path: of several detections at a time (cameras, ghosts), the one nearest the previous sample;
// a detection farther than a ball can travel is left out until the path has been lost for 0.2 s.
std::vector<BallSample> ball_path(const std::vector<BallSample>& detections) {
  std::vector<BallSample> path;
  for (size_t i = 0; i < detections.size();) {
    size_t j = i;
    while (j < detections.size() && detections[j].t_s == detections[i].t_s) ++j;
    std::optional<BallSample> best;
    double best_d = 0.0;
    for (size_t k = i; k < j; ++k) {
      const double d = path.empty() ? 0.0 : (detections[k].pos_m - path.back().pos_m).norm();
      if (!best || d < best_d) best = detections[k], best_d = d;
    }
    const double dt = path.empty() ? 1.0 : detections[i].t_s - path.back().t_s;
    if (path.empty() || dt > 0.2 || best_d <= 0.05 + 10.0 * dt) path.push_back(*best);
    i = j;
  }
  return path;
}

// Least-squares velocity of the path's samples [lo, hi); none with too few samples.
std::optional<Vec2> fit_velocity(std::vector<BallSample>::const_iterator lo,
                                 std::vector<BallSample>::const_iterator hi) {
  if (static_cast<size_t>(hi - lo) < kMinFitSamples) return std::nullopt;
  double mt = 0.0;
  Vec2 mp = Vec2::Zero();
  for (auto it = lo; it != hi; ++it) mt += it->t_s, mp += it->pos_m;
  const double n = static_cast<double>(hi - lo);
  mt /= n, mp /= n;
  double stt = 0.0;
  Vec2 stp = Vec2::Zero();
  for (auto it = lo; it != hi; ++it) stt += (it->t_s - mt) * (it->t_s - mt), stp += (it->t_s - mt) * (it->pos_m - mp);
  if (stt <= 0.0) return std::nullopt;
  return Vec2(stp / stt);
}

// The ball's velocity on one side of path sample `i` (itself included): a fit over kFitSpanS, or, where the
// cameras saw the ball fewer than kMinFitSamples times in that span (detections missed at the kick, the ball
// hidden under the kicker's dribbler, one camera at a low frame rate), over the kMinFitSamples samples nearest
// to it on that side when they span at most kGapFitSpanS.
std::optional<Vec2> velocity_before(const std::vector<BallSample>& path, size_t i) {
  const auto end = path.begin() + static_cast<std::ptrdiff_t>(i) + 1;
  auto lo = std::lower_bound(path.begin(), end, path[i].t_s - kFitSpanS,
                             [](const BallSample& s, double t) { return s.t_s < t; });
  if (static_cast<size_t>(end - lo) < kMinFitSamples && i + 1 >= kMinFitSamples &&
      path[i].t_s - path[i + 1 - kMinFitSamples].t_s <= kGapFitSpanS) {
    lo = end - static_cast<std::ptrdiff_t>(kMinFitSamples);
  }
  return fit_velocity(lo, end);
}

std::optional<Vec2> velocity_after(const std::vector<BallSample>& path, size_t i) {
  const auto begin = path.begin() + static_cast<std::ptrdiff_t>(i);
  auto hi = std::upper_bound(begin, path.end(), path[i].t_s + kFitSpanS,
                             [](double t, const BallSample& s) { return t < s.t_s; });
  if (static_cast<size_t>(hi - begin) < kMinFitSamples && i + kMinFitSamples <= path.size() &&
      path[i + kMinFitSamples - 1].t_s - path[i].t_s <= kGapFitSpanS) {
    hi = begin + static_cast<std::ptrdiff_t>(kMinFitSamples);
  }
  return fit_velocity(begin, hi);
}

// The robot's sample nearest `t` within 50 ms.
std::optional<RobotSample> robot_at(const std::vector<RobotSample>& samples, double t) {
  auto it =
      std::lower_bound(samples.begin(), samples.end(), t, [](const RobotSample& s, double x) { return s.t_s < x; });
  std::optional<RobotSample> best;
  for (auto c : {it, it == samples.begin() ? it : it - 1}) {
    if (c == samples.end()) continue;
    if (std::abs(c->t_s - t) <= 0.05 && (!best || std::abs(c->t_s - t) < std::abs(best->t_s - t))) best = *c;
  }
  return best;
}

bool commanded_kick(const Recording& rec, uint32_t robot_id, double t) {
  auto it = rec.kick_commands.find(robot_id);
  if (it == rec.kick_commands.end()) return false;
  auto c = std::lower_bound(it->second.begin(), it->second.end(), t - kCommandBeforeS);
  return c != it->second.end() && *c <= t + kCommandAfterS;
}

// Candidate onsets that pass `accept`, merged by time: of candidates less than kSameKickS apart, the one with the
// largest gain stands for the kick.
template <typename Accept>
std::vector<TruthKick> find_kicks(const Recording& rec, const std::vector<BallSample>& path, Accept accept) {
  std::vector<TruthKick> kicks;
  for (size_t i = 0; i < path.size(); ++i) {
    const BallSample& s = path[i];
    const auto before = velocity_before(path, i);
    const auto after = velocity_after(path, i);
    if (!before || !after) continue;
    const double gain = after->norm() - before->norm();
    if (gain <= kMinGainMps || after->norm() <= kMinLeaveMps) continue;
    for (const auto& [key, samples] : rec.robots) {
      const auto r = robot_at(samples, s.t_s);
      if (!r || (s.pos_m - r->pos_m).norm() > kNearRobotM) continue;
      if (!accept(key.first, key.second, *r, s, *after)) continue;
      if (!kicks.empty() && s.t_s - kicks.back().t_s < kSameKickS) {
        if (gain > kicks.back().gain_mps) kicks.back() = {s.t_s, key.first, key.second, gain};
      } else {
        kicks.push_back({s.t_s, key.first, key.second, gain});
      }
    }
  }
  return kicks;
}

Recording read_recording() {
  auto spec = csv::detect_preset(kDataset.string());
  EXPECT_TRUE(spec.has_value());
  auto reader = csv::DatasetReader::open(*spec);
  EXPECT_TRUE(reader.ok()) << reader.error().message;
  Recording rec;
  std::vector<BallSample> detections;
  csv::DatasetRecord r;
  while (reader->next(r)) {
    switch (r.kind) {
      case csv::DatasetRecord::Kind::kDetection:
        for (const auto& b : r.frame.balls) detections.push_back({r.t_s, b.pos_m});
        for (const auto& robot : r.frame.robots) {
          if (!robot.id || !robot.orientation_rad) continue;
          rec.robots[{robot.team, *robot.id}].push_back({r.t_s, robot.pos_m, *robot.orientation_rad});
        }
        break;
      case csv::DatasetRecord::Kind::kReferee:
        rec.referee.emplace_back(r.t_s, r.referee.command);
        break;
      case csv::DatasetRecord::Kind::kCommand:
        if (r.command.kick_speed_mps > 0.0) rec.kick_commands[r.command.robot_id].push_back(r.t_s);
        break;
      case csv::DatasetRecord::Kind::kGap:
        break;
    }
  }
  rec.ball = ball_path(detections);
  return rec;
}

struct ReportedKick {
  double t_s;
  std::string team;
  std::optional<uint32_t> robot_id;
};

std::vector<ReportedKick> reported_kicks(const std::string& db) {
  std::vector<ReportedKick> kicks;
  for (const auto& row : kickscope::testing::sql_rows(db, "SELECT t_s, team, robot_id FROM kicks ORDER BY t_s")) {
    const auto a = row.find('|'), b = row.find('|', a + 1);
    const std::string id = row.substr(b + 1);
    kicks.push_back({std::stod(row.substr(0, a)), row.substr(a + 1, b - a - 1),
                     id == "NULL" ? std::nullopt : std::optional<uint32_t>(std::stoul(id))});
  }
  return kicks;
}

std::optional<Command> command_at(const Recording& rec, double t) {
  std::optional<Command> c;
  for (const auto& [ts, cmd] : rec.referee) {
    if (ts > t) break;
    c = cmd;
  }
  return c;
}

bool stopped_by_hand(Command c) {
  return c == Command::kHalt || c == Command::kTimeoutYellow || c == Command::kTimeoutBlue ||
         c == Command::kBallPlacementYellow || c == Command::kBallPlacementBlue;
}

struct Found {
  int right_robot = 0, other_robot = 0, missed = 0;
  std::vector<double> time_errors_s;
  std::vector<std::string> wrong;  // the truth kicks not found with the right robot, for the log
};

Found match(const std::vector<TruthKick>& truth, const std::vector<ReportedKick>& reported) {
  Found f;
  const char* yellow = "yellow";
  for (const auto& k : truth) {
    const std::string team = k.team == TeamColor::kYellow ? yellow : "blue";
    const ReportedKick* right = nullptr;
    const ReportedKick* any = nullptr;
    for (const auto& r : reported) {
      if (std::abs(r.t_s - k.t_s) > kMatchS) continue;
      if (!any || std::abs(r.t_s - k.t_s) < std::abs(any->t_s - k.t_s)) any = &r;
      if (r.team == team && r.robot_id == k.robot_id &&
          (!right || std::abs(r.t_s - k.t_s) < std::abs(right->t_s - k.t_s))) {
        right = &r;
      }
    }
    if (right) {
      ++f.right_robot;
      f.time_errors_s.push_back(std::abs(right->t_s - k.t_s));
      continue;
    }
    char line[160];
    if (any) {
      ++f.other_robot;
      std::snprintf(line, sizeof line, "%.2f s %s %u: credited to %s %s at %.2f s", k.t_s, team.c_str(), k.robot_id,
                    any->team.c_str(), any->robot_id ? std::to_string(*any->robot_id).c_str() : "-", any->t_s);
    } else {
      ++f.missed;
      std::snprintf(line, sizeof line, "%.2f s %s %u: missed", k.t_s, team.c_str(), k.robot_id);
    }
    f.wrong.emplace_back(line);
  }
  return f;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The opponents' heuristic: the ball at robot r's front (bearing within kFrontConeRad of its heading), leaving
// within `leave_cone_rad` of the heading, and >= kAwayM from the robot throughout 0.15-0.3 s later.
bool kicked_by_geometry(const Recording& rec, TeamColor team, uint32_t id, const RobotSample& r, const BallSample& s,
                        const Vec2& v, double leave_cone_rad) {
  const Vec2 heading(std::cos(r.heading_rad), std::sin(r.heading_rad));
  if (angle_between(s.pos_m - r.pos_m, heading) > kFrontConeRad || angle_between(v, heading) > leave_cone_rad) {
    return false;
  }
  const auto& samples = rec.robots.at({team, id});
  int checked = 0;
  for (const auto& b : rec.ball) {
    if (b.t_s < s.t_s + 0.15) continue;
    if (b.t_s > s.t_s + 0.3) break;
    const auto later = robot_at(samples, b.t_s);
    if (later && (b.pos_m - later->pos_m).norm() < kAwayM) return false;
    ++checked;
  }
  return checked > 0;
}

TEST(real_kicks, kicks_and_kickers_on_the_shared_recording_hold_todays_levels) {
  if (!fs::exists(kDataset)) GTEST_SKIP() << "real data not available: " << kDataset;
  // A measurement of the analysis, not of input handling: the sanitizer pass covers the dataset reader through
  // csv_dataset_test, the fuzz replay and dataset_import.
  if (kickscope::testing::kSanitized) GTEST_SKIP() << "an accuracy measurement: the normal build runs it";
  kickscope::testing::TempDir dir;
  const std::string db = dir.file("real.db");
  const auto imported = kickscope::testing::run_kickscope("import '" + kDataset.string() + "' --db '" + db + "'");
  ASSERT_EQ(imported.exit_code, 0) << imported.err;
  const auto reported = reported_kicks(db);
  const Recording rec = read_recording();
  ASSERT_GT(rec.ball.size(), 1000u);

  // RobôCIn (yellow, the commanding team): commanded to kick, ball leaving within 60 degrees of the heading.
  const auto robocin = find_kicks(
      rec, rec.ball, [&](TeamColor team, uint32_t id, const RobotSample& r, const BallSample&, const Vec2& v) {
        const Vec2 heading(std::cos(r.heading_rad), std::sin(r.heading_rad));
        return team == TeamColor::kYellow && commanded_kick(rec, id, r.t_s) &&
               angle_between(v, heading) <= kHeadingConeRad;
      });
  // Opponents (blue): ball at the robot's front, leaving along its heading, >= 0.3 m away 0.15-0.3 s later.
  const auto opponents = find_kicks(
      rec, rec.ball, [&](TeamColor team, uint32_t id, const RobotSample& r, const BallSample& s, const Vec2& v) {
        return team == TeamColor::kBlue && kicked_by_geometry(rec, team, id, r, s, v, kFrontConeRad);
      });
  // RobôCIn's kicks that no kick command covers: its free kicks and kick-offs (there the commands file holds no
  // kick command of the kicker, only the keeper's armed chip) and a few kicks in play. Found by the opponents'
  // heuristic, with the RobôCIn truth's leaving cone (its kicks at the corners leave 45-55 degrees off the
  // heading).
  const auto robocin_uncommanded = find_kicks(
      rec, rec.ball, [&](TeamColor team, uint32_t id, const RobotSample& r, const BallSample& s, const Vec2& v) {
        return team == TeamColor::kYellow && !commanded_kick(rec, id, r.t_s) &&
               kicked_by_geometry(rec, team, id, r, s, v, kHeadingConeRad);
      });

  const Found yellow = match(robocin, reported);
  const Found blue = match(opponents, reported);
  const Found uncommanded = match(robocin_uncommanded, reported);
  int in_stoppage = 0, near_no_truth = 0, in_play = 0, placement_truth = 0;
  int in_halt_or_timeout = 0;  // the goal: none (a placement is by robots, which may pass the ball)
  for (const auto& r : reported) {
    const auto near = [&](const std::vector<TruthKick>& truth) {
      return std::any_of(truth.begin(), truth.end(),
                         [&](const TruthKick& k) { return std::abs(k.t_s - r.t_s) <= kMatchS; });
    };
    const auto c = command_at(rec, r.t_s);
    // Both teams place the ball by robot, which may pass it: a kick of the truth during a placement is one.
    const bool placement = c && (*c == Command::kBallPlacementYellow || *c == Command::kBallPlacementBlue);
    if (placement && (near(robocin) || near(robocin_uncommanded) || near(opponents))) {
      ++placement_truth;
      continue;
    }
    if (c && stopped_by_hand(*c)) {
      ++in_stoppage;
      if (*c != Command::kBallPlacementYellow && *c != Command::kBallPlacementBlue) ++in_halt_or_timeout;
      std::printf("real kicks: %.2f s %s during referee command %d\n", r.t_s, r.team.c_str(), static_cast<int>(*c));
      continue;
    }
    ++in_play;
    if (!near(robocin) && !near(robocin_uncommanded) && !near(opponents)) {
      ++near_no_truth;
      std::printf("real kicks: %.2f s %s %s near no truth kick\n", r.t_s, r.team.c_str(),
                  r.robot_id ? std::to_string(*r.robot_id).c_str() : "-");
    }
  }
  for (const auto& [label, f] : {std::pair{"", &yellow}, {"(no kick command) ", &uncommanded}, {"", &blue}}) {
    for (const auto& w : f->wrong) std::printf("real kicks: truth %s%s\n", label, w.c_str());
  }
  std::printf("real kicks: %zu reported (%d during play)\n", reported.size(), in_play);
  std::printf("real kicks: RobôCIn truth %zu: right robot %d, another robot %d, missed %d; median time error %.0f ms\n",
              robocin.size(), yellow.right_robot, yellow.other_robot, yellow.missed,
              1000.0 * median(yellow.time_errors_s));
  std::printf("real kicks: RobôCIn truth without a kick command %zu: right robot %d, another robot %d, missed %d\n",
              robocin_uncommanded.size(), uncommanded.right_robot, uncommanded.other_robot, uncommanded.missed);
  std::printf("real kicks: opponents' truth %zu: found %d (right robot %d), missed %d\n", opponents.size(),
              blue.right_robot + blue.other_robot, blue.right_robot, blue.missed);
  std::printf(
      "real kicks: during Halt/Timeout/placement %d (and %d truth kicks during placements); during play near no "
      "truth kick %d (%.1f %%)\n",
      in_stoppage, placement_truth, near_no_truth, in_play > 0 ? 100.0 * near_no_truth / in_play : 0.0);

  // Ball-only windows: the same recording without its robot files (links to the other files), where no kicker
  // is known; a truth kick counts as found by time when a reported kick lies within kMatchS of it.
  const fs::path ball_only = dir.file("ball-only");
  fs::create_directories(ball_only);
  for (const auto& e : fs::directory_iterator(kDataset)) {
    const std::string name = e.path().filename().string();
    if (name.size() < 10 || name.substr(name.size() - 10) != "robots.csv")
      fs::create_symlink(e.path(), ball_only / name);
  }
  const std::string ball_only_db = dir.file("ball-only.db");
  const auto imported_ball_only =
      kickscope::testing::run_kickscope("import '" + ball_only.string() + "' --db '" + ball_only_db + "'");
  ASSERT_EQ(imported_ball_only.exit_code, 0) << imported_ball_only.err;
  const auto reported_ball_only = reported_kicks(ball_only_db);
  const auto found = [&](const TruthKick& k) {
    return std::any_of(reported_ball_only.begin(), reported_ball_only.end(),
                       [&](const ReportedKick& r) { return std::abs(r.t_s - k.t_s) <= kMatchS; });
  };
  const auto found_by_time = [&](const std::vector<TruthKick>& truth) {
    return std::count_if(truth.begin(), truth.end(), found);
  };
  const auto robocin_by_time = found_by_time(robocin);
  for (const auto& k : robocin) {
    if (!found(k)) std::printf("real kicks: ball only: truth %.2f s yellow %u missed\n", k.t_s, k.robot_id);
  }
  std::printf("real kicks: ball only: %zu reported; RobôCIn truth found by time %td of %zu, opponents' %td of %zu\n",
              reported_ball_only.size(), robocin_by_time, robocin.size(), found_by_time(opponents), opponents.size());

  // Today's levels as floors (see docs/analysis.md, "Real data").
  EXPECT_GE(robocin.size(), 25u);
  EXPECT_GE(robocin_uncommanded.size(), 10u);
  EXPECT_GE(opponents.size(), 60u);
  EXPECT_GE(yellow.right_robot, 33);  // of 34 (32 before a second camera's view of a robot was that moment)
  EXPECT_LE(1000.0 * median(yellow.time_errors_s), 10.0);
  EXPECT_GE(uncommanded.right_robot, 16);
  EXPECT_GE(blue.right_robot + blue.other_robot, 132);  // of 137 (129 before a robot that held a hidden ball)
  EXPECT_LE(in_stoppage, 2);                            // all in robot ball placements (see in_halt_or_timeout)
  EXPECT_LE(near_no_truth, 2);  // 3 before the nearest robot too needed the ball at its front; 20 before the truth held
                                // RobôCIn's uncommanded kicks and fits across gaps
  EXPECT_GE(robocin_by_time, 33);  // ball only, of 34 (31 before the kick gate opened without robots); goal 90 %
  EXPECT_EQ(in_halt_or_timeout, 0);
}

}  // namespace
}  // namespace kickscope::pipeline::real_kicks
