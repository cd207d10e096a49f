// Localisation accuracy from a log's telemetry against the truth file or the log's vision (see rcj_localization.h).
#include "kickscope/sim/rcj_localization.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <tuple>

#include <nlohmann/json.hpp>

#include "kickscope/core/text.h"
#include "kickscope/core/units.h"
#include "kickscope/importers/ssl_log.h"
#include "kickscope/importers/ssl_messages.h"

namespace kickscope::sim {

namespace {

using Json = nlohmann::ordered_json;

/// Reference poses are matched to telemetry samples by time in units of 10 microseconds.
int64_t time_key(double t_s) {
  return std::llround(t_s * 1e5);
}

struct RefPose {
  TeamColor team;
  uint32_t id;
  Vec2 pos_m;
  std::optional<double> theta_rad;
};

struct Sample {
  double t_s;
  TeamColor team;
  uint32_t id;
  std::optional<Vec3> est;
};

TeamColor team_from(const std::string& s) {
  return s == "yellow" ? TeamColor::kYellow : s == "blue" ? TeamColor::kBlue : TeamColor::kUnknown;
}

/// Truth poses by time key. Errors: the file cannot be opened.
Result<std::map<int64_t, std::vector<RefPose>>> read_truth(const std::string& path,
                                                           std::vector<std::string>& problems) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot open the truth file"};
  std::map<int64_t, std::vector<RefPose>> out;
  std::string line;
  uint64_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    const Json j = Json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object()) {
      problems.push_back(where + "not a JSON object; skipped");
      continue;
    }
    if (!j.contains("type") || !j["type"].is_string() || !j.contains("t") || !j["t"].is_number()) {
      problems.push_back(where + "no \"t\" number and \"type\" string; skipped");
      continue;
    }
    if (j["type"] != "robot_poses") continue;
    const double t = j["t"].get<double>();
    std::vector<RefPose> poses;
    bool ok = j.contains("robots") && j["robots"].is_array();
    if (ok) {
      for (const Json& r : j["robots"]) {
        if (!r.is_object() || !r.contains("team") || !r["team"].is_string() || !r.contains("robot") ||
            !r["robot"].is_number_unsigned() || !r.contains("pos") || !r["pos"].is_array() || r["pos"].size() != 2 ||
            !r["pos"][0].is_number() || !r["pos"][1].is_number()) {
          ok = false;
          break;
        }
        RefPose p{team_from(r["team"].get<std::string>()), r["robot"].get<uint32_t>(),
                  Vec2(r["pos"][0].get<double>(), r["pos"][1].get<double>()), std::nullopt};
        if (r.contains("theta") && r["theta"].is_number()) p.theta_rad = r["theta"].get<double>();
        poses.push_back(p);
      }
    }
    if (!ok) {
      problems.push_back(where + "robot_poses needs \"robots\": [{\"team\", \"robot\", \"pos\": [x, y]}]; skipped");
      continue;
    }
    out[time_key(t)] = std::move(poses);
  }
  if (out.empty()) problems.push_back(path + ": no robot_poses lines (not a RoboCupJunior simulator truth file?)");
  return out;
}

std::optional<double> mean(double sum, uint64_t n, double scale) {
  if (n == 0) return std::nullopt;
  return scale * sum / static_cast<double>(n);
}

std::string cell(std::optional<double> v) {
  return v ? format_text("%.2f", *v) : "-";
}

Json stats_json(const DeviationStats& s) {
  Json j;
  j["samples"] = s.samples;
  auto put = [&](const char* k, std::optional<double> v) {
    if (v) {
      j[k] = std::round(*v * 1000.0) / 1000.0;
    } else {
      j[k] = nullptr;
    }
  };
  put("mad_x_cm", s.mad_x_cm());
  put("mad_y_cm", s.mad_y_cm());
  put("mad_heading_deg", s.mad_heading_deg());
  return j;
}

}  // namespace

void DeviationStats::add(double dx_m, double dy_m, double dheading_rad) {
  samples += 1;
  sum_abs_x_m += std::abs(dx_m);
  sum_abs_y_m += std::abs(dy_m);
  sum_abs_heading_rad += std::abs(dheading_rad);
}

void DeviationStats::add(const DeviationStats& o) {
  samples += o.samples;
  sum_abs_x_m += o.sum_abs_x_m;
  sum_abs_y_m += o.sum_abs_y_m;
  sum_abs_heading_rad += o.sum_abs_heading_rad;
}

std::optional<double> DeviationStats::mad_x_cm() const {
  return mean(sum_abs_x_m, samples, 100.0);
}
std::optional<double> DeviationStats::mad_y_cm() const {
  return mean(sum_abs_y_m, samples, 100.0);
}
std::optional<double> DeviationStats::mad_heading_deg() const {
  return mean(sum_abs_heading_rad, samples, kDegPerRad);
}

Result<LocalizationReport> measure_localization(const std::string& log_path,
                                                const std::optional<std::string>& truth_path, double near_m) {
  LocalizationReport rep;
  rep.log_path = log_path;
  rep.truth_path = truth_path;
  rep.near_m = near_m;
  std::map<int64_t, std::vector<RefPose>> truth;
  if (truth_path) {
    auto t = read_truth(*truth_path, rep.problems);
    if (!t.ok()) return t.error();
    truth = std::move(t).value();
  }

  auto reader = ssl_log::LogReader::open(log_path);
  if (!reader.ok()) return reader.error();
  ssl_log::MessageDecoder decoder;
  ssl_log::Record rec;
  std::vector<RobotTelemetry> telemetry;
  VisionPacket vision;
  std::vector<Sample> samples;
  // Vision reference: per robot, detections (capture time, position, orientation) in arrival order.
  std::map<std::pair<TeamColor, uint32_t>, std::vector<std::tuple<double, Vec2, double>>> seen;
  while (reader->next(rec)) {
    auto bad = [&](const Status& st) {
      rep.problems.push_back(log_path + ":" + std::to_string(rec.offset) + ": " + ssl_log::type_name(rec.type) +
                             " record: " + st.error().message + "; skipped");
    };
    if (rec.type == ssl_log::kKickscopeTelemetry) {
      if (Status st = decoder.decode_telemetry(rec.payload, telemetry); !st.ok()) {
        bad(st);
        continue;
      }
      for (const RobotTelemetry& s : telemetry) samples.push_back(Sample{s.t_s, s.team, s.id, s.est_pose});
    } else if (rec.type == ssl_log::kVision2014 && !truth_path) {
      if (Status st = decoder.decode_vision(rec.payload, false, vision); !st.ok()) {
        bad(st);
        continue;
      }
      if (!vision.detection) continue;
      for (const RobotDetection& d : vision.detection->robots) {
        if (!d.id) continue;
        seen[std::make_pair(d.team, *d.id)].emplace_back(vision.detection->t_capture_s, d.pos_m,
                                                         d.orientation_rad.value_or(0.0));
      }
    }
  }
  if (reader->error()) rep.problems.push_back(reader->error()->message);
  for (auto& [key, v] : seen) {
    std::stable_sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return std::get<0>(a) < std::get<0>(b); });
  }

  // The reference pose of one robot at time t: truth at the same instant, or the nearest detection within 20 ms.
  auto reference = [&](double t, TeamColor team, uint32_t id) -> std::optional<RefPose> {
    if (truth_path) {
      const auto it = truth.find(time_key(t));
      if (it == truth.end()) return std::nullopt;
      for (const RefPose& p : it->second) {
        if (p.team == team && p.id == id) return p;
      }
      return std::nullopt;
    }
    const auto it = seen.find({team, id});
    if (it == seen.end() || it->second.empty()) return std::nullopt;
    const auto& v = it->second;
    auto pos = std::lower_bound(v.begin(), v.end(), t, [](const auto& a, double x) { return std::get<0>(a) < x; });
    std::optional<RefPose> best;
    double best_dt = 0.02;
    for (auto cand : {pos, pos == v.begin() ? pos : std::prev(pos)}) {
      if (cand == v.end()) continue;
      const double d = std::abs(std::get<0>(*cand) - t);
      if (d <= best_dt) {
        best_dt = d;
        best = RefPose{team, id, std::get<1>(*cand), std::get<2>(*cand)};
      }
    }
    return best;
  };

  std::map<std::pair<TeamColor, uint32_t>, RobotLocalization> robots;
  // Robots present in the log at each sample time, for the "another robot near" test.
  std::map<int64_t, std::vector<std::pair<TeamColor, uint32_t>>> present;
  for (const Sample& s : samples) present[time_key(s.t_s)].push_back({s.team, s.id});
  bool any_estimate = false;
  for (const Sample& s : samples) {
    RobotLocalization& r = robots[{s.team, s.id}];
    r.team = s.team;
    r.id = s.id;
    if (!s.est) {
      r.no_estimate += 1;
      continue;
    }
    any_estimate = true;
    const std::optional<RefPose> ref = reference(s.t_s, s.team, s.id);
    if (!ref) {
      r.unmatched += 1;
      continue;
    }
    bool near = false;
    for (const auto& [team, id] : present[time_key(s.t_s)]) {
      if (team == s.team && id == s.id) continue;
      const std::optional<RefPose> o = reference(s.t_s, team, id);
      if (o && (o->pos_m - ref->pos_m).norm() < near_m) near = true;
    }
    const double dh = ref->theta_rad ? wrap_angle(s.est->z() - *ref->theta_rad) : 0.0;
    (near ? r.near : r.alone).add(s.est->x() - ref->pos_m.x(), s.est->y() - ref->pos_m.y(), dh);
  }
  if (!any_estimate) {
    rep.problems.push_back(log_path + ": no pose estimates in the telemetry (record 10100 without est_x/est_y)");
  }
  for (auto& [key, r] : robots) {
    rep.near.add(r.near);
    rep.alone.add(r.alone);
    rep.robots.push_back(r);
  }
  return rep;
}

std::string format_localization(const LocalizationReport& rep) {
  std::string out;
  char buf[256];
  out += "Localisation: " + rep.log_path + " against " +
         (rep.truth_path ? "the truth " + *rep.truth_path : std::string("the log's vision detections")) + "\n";
  std::snprintf(buf, sizeof buf,
                "Mean absolute deviation of the robots' own pose estimates (x, y in cm; heading in degrees); "
                "\"near\": another robot within %.2f m.\n",
                rep.near_m);
  out += buf;
  std::snprintf(buf, sizeof buf, "%-10s | %8s %7s %7s %7s | %8s %7s %7s %7s | %8s %7s %7s %7s\n", "robot", "near n",
                "x", "y", "head", "alone n", "x", "y", "head", "all n", "x", "y", "head");
  out += buf;
  auto row = [&](const std::string& name, const DeviationStats& near, const DeviationStats& alone) {
    DeviationStats all = near;
    all.add(alone);
    std::snprintf(buf, sizeof buf, "%-10s | %8llu %7s %7s %7s | %8llu %7s %7s %7s | %8llu %7s %7s %7s\n", name.c_str(),
                  static_cast<unsigned long long>(near.samples), cell(near.mad_x_cm()).c_str(),
                  cell(near.mad_y_cm()).c_str(), cell(near.mad_heading_deg()).c_str(),
                  static_cast<unsigned long long>(alone.samples), cell(alone.mad_x_cm()).c_str(),
                  cell(alone.mad_y_cm()).c_str(), cell(alone.mad_heading_deg()).c_str(),
                  static_cast<unsigned long long>(all.samples), cell(all.mad_x_cm()).c_str(),
                  cell(all.mad_y_cm()).c_str(), cell(all.mad_heading_deg()).c_str());
    out += buf;
  };
  uint64_t no_estimate = 0;
  uint64_t unmatched = 0;
  for (const RobotLocalization& r : rep.robots) {
    row(std::string(to_string(r.team)) + " " + std::to_string(r.id), r.near, r.alone);
    no_estimate += r.no_estimate;
    unmatched += r.unmatched;
  }
  row("overall", rep.near, rep.alone);
  std::snprintf(buf, sizeof buf, "%llu samples without an estimate, %llu estimates without a reference pose.\n",
                static_cast<unsigned long long>(no_estimate), static_cast<unsigned long long>(unmatched));
  out += buf;
  return out;
}

std::string localization_json(const LocalizationReport& rep) {
  Json j;
  j["log"] = rep.log_path;
  j["reference"] = rep.truth_path ? "truth" : "vision";
  if (rep.truth_path) j["truth"] = *rep.truth_path;
  j["near_m"] = rep.near_m;
  Json robots = Json::array();
  for (const RobotLocalization& r : rep.robots) {
    Json o;
    o["team"] = std::string(to_string(r.team));
    o["robot"] = r.id;
    o["near"] = stats_json(r.near);
    o["alone"] = stats_json(r.alone);
    DeviationStats all = r.near;
    all.add(r.alone);
    o["all"] = stats_json(all);
    o["no_estimate"] = r.no_estimate;
    o["unmatched"] = r.unmatched;
    robots.push_back(o);
  }
  j["robots"] = robots;
  DeviationStats all = rep.near;
  all.add(rep.alone);
  j["overall"] = Json{{"near", stats_json(rep.near)}, {"alone", stats_json(rep.alone)}, {"all", stats_json(all)}};
  j["problems"] = rep.problems;
  return j.dump(2) + "\n";
}

}  // namespace kickscope::sim
