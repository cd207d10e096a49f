// Real data: RobôCIn's commands against its robots' vision tracks (the real-data folder ../shared/data/real,
// README; robocin-div-a, windows 0, 1
// and 3). The command frame is not documented; it is decided here by which frame fits the tracks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "kickscope/analyzer/velocity.h"

namespace kickscope::analysis {
namespace {

const std::string kDir = std::string(KICKSCOPE_SHARED_DIR) + "/data/real/robocin-div-a/robocin-vs-tigers";

std::vector<std::vector<std::string>> read_rows(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    rows.push_back(std::move(cells));
  }
  return rows;
}

struct RobotData {
  std::vector<LocalVelocitySample> cmd;  ///< (move_x, move_y, move_w) as given
  std::vector<PoseSample> poses;         ///< allies from processed_robots, metres
};

std::map<int, RobotData> load_window(int n) {
  std::map<int, RobotData> robots;
  const std::string base = kDir + "/kickEvent" + std::to_string(n);
  // commands: timestamp,robot_id,move_x,move_y,move_w,...
  for (const auto& r : read_rows(base + "_commands.csv")) {
    LocalVelocitySample s;
    s.t_s = std::stod(r[0]);
    s.vel = Vec3(std::stod(r[2]), std::stod(r[3]), std::stod(r[4]));
    robots[std::stoi(r[1])].cmd.push_back(s);
  }
  // processed_robots: timestamp,team,robot_id,position_x,position_y,position_w,...
  for (const auto& r : read_rows(base + "_processed_robots.csv")) {
    if (r[1] != "allies") continue;
    PoseSample p;
    p.t_s = std::stod(r[0]);
    p.pos_m = Vec2(std::stod(r[3]), std::stod(r[4])) * 1e-3;
    p.theta_rad = std::stod(r[5]);
    auto& poses = robots[std::stoi(r[2])].poses;
    if (poses.empty() || p.t_s > poses.back().t_s) poses.push_back(p);
  }
  return robots;
}

/// The measured velocity in the field frame (x, y) with omega, for the "field frame" hypothesis.
std::vector<LocalVelocitySample> to_field(const std::vector<LocalVelocitySample>& local,
                                          const std::vector<PoseSample>& poses) {
  std::vector<LocalVelocitySample> out;
  size_t j = 0;
  for (const LocalVelocitySample& s : local) {
    while (j + 1 < poses.size() && poses[j + 1].t_s <= s.t_s) ++j;
    const double c = std::cos(poses[j].theta_rad), sn = std::sin(poses[j].theta_rad);
    out.push_back({s.t_s, Vec3(c * s.vel.x() - sn * s.vel.y(), sn * s.vel.x() + c * s.vel.y(), s.vel.z())});
  }
  return out;
}

TEST(robocin_test, command_frame_and_tracking_per_robot) {
  if (!std::filesystem::exists(kDir)) GTEST_SKIP() << "real data not found: " << kDir;
  double sum_local = 0, sum_field = 0;
  int robots_seen = 0;
  for (int window : {0, 1, 3}) {
    for (const auto& [id, d] : load_window(window)) {
      if (d.cmd.size() < 100 || d.poses.size() < 100) continue;
      const auto measured_local = local_velocity_from_poses(d.poses, 0.05);
      const auto measured_field = to_field(measured_local, d.poses);
      VelocityOptions o;
      o.max_gap_s = 0.2;
      o.max_lag_s = 0.5;
      const TrackingReport local = track_velocity(d.cmd, measured_local, o);
      const TrackingReport field = track_velocity(d.cmd, measured_field, o);
      const double e_local = local.axes[0].rmse_aligned + local.axes[1].rmse_aligned;
      const double e_field = field.axes[0].rmse_aligned + field.axes[1].rmse_aligned;
      sum_local += e_local;
      sum_field += e_field;
      ++robots_seen;
      std::printf(
          "window %d robot %d: local-frame hypothesis rmse x %.3f y %.3f | field-frame hypothesis rmse x %.3f y "
          "%.3f || local: rmse x %.3f y %.3f, max x %.2f y %.2f, latency x %.0f ms y %.0f ms, w rmse %.2f rad/s "
          "latency %.0f "
          "ms\n",
          window, id, local.axes[0].rmse_aligned, local.axes[1].rmse_aligned, field.axes[0].rmse_aligned,
          field.axes[1].rmse_aligned, local.axes[0].rmse, local.axes[1].rmse, local.axes[0].max_abs_error,
          local.axes[1].max_abs_error, local.axes[0].latency_s * 1e3, local.axes[1].latency_s * 1e3, local.axes[2].rmse,
          local.axes[2].latency_s * 1e3);
    }
  }
  ASSERT_GT(robots_seen, 3);
  std::printf("sum of aligned rmse over robots: local %.2f, field %.2f m/s\n", sum_local, sum_field);
  // Decision: move_x/move_y are in the robot's local frame (x forward, y left), in m/s: against the tracks
  // rotated into the robot frame they fit with less than half the error of the field-frame reading.
  EXPECT_LT(sum_local, 0.5 * sum_field);
}

}  // namespace
}  // namespace kickscope::analysis
