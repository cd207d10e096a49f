// Real-log inputs for regression runs: one robot's recorded commands and tracked poses from CSV exports, cut to
// a time window and shifted to start at 0.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "kickscope/sim/scenario.h"

namespace kickscope::sim {
namespace {

struct CsvTable {
  std::map<std::string, size_t> columns;
  std::vector<std::vector<std::string>> rows;
  std::vector<size_t> offsets;  ///< byte offset of each row in the file
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) cells.push_back(cell);
  return cells;
}

Result<CsvTable> read_csv(const std::string& path, const std::vector<std::string>& needed) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot read recorded data"};
  CsvTable t;
  std::string line;
  if (!std::getline(in, line)) return Error{path + ":0: empty file, expected a CSV header"};
  size_t offset = line.size() + 1;
  const std::vector<std::string> header = split(line);
  for (size_t i = 0; i < header.size(); ++i) t.columns[header[i]] = i;
  for (const std::string& c : needed) {
    if (!t.columns.count(c)) return Error{path + ":0: no column " + c};
  }
  while (std::getline(in, line)) {
    t.offsets.push_back(offset);
    offset += line.size() + 1;
    t.rows.push_back(split(line));
  }
  return t;
}

/// The cell of `column` in row `i` as a number, or an error "path:offset: column: not a number".
Result<double> number(const CsvTable& t, size_t i, const std::string& column, const std::string& path) {
  const size_t c = t.columns.at(column);
  const std::string where = path + ":" + std::to_string(t.offsets[i]) + ": " + column;
  if (c >= t.rows[i].size()) return Error{where + ": missing"};
  const std::string& s = t.rows[i][c];
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v)) return Error{where + ": not a number"};
  return v;
}

}  // namespace

Status load_recorded(const RecordedSource& src, ScenarioSpec& spec) {
  if (!(src.t_end_s > src.t_start_s)) return Error{src.commands_csv + ": t_end_s must be after t_start_s"};
  auto cmds = read_csv(src.commands_csv, {"timestamp", "robot_id", "move_x", "move_y", "move_w"});
  if (!cmds) return cmds.error();
  auto poses = read_csv(src.poses_csv, {"timestamp", "team", "robot_id", "position_x", "position_y", "position_w"});
  if (!poses) return poses.error();
  spec.commands.clear();
  spec.recorded_poses.clear();
  for (size_t i = 0; i < cmds->rows.size(); ++i) {
    auto id = number(*cmds, i, "robot_id", src.commands_csv);
    if (!id) return id.error();
    if (static_cast<int>(*id) != src.robot_id) continue;
    auto t = number(*cmds, i, "timestamp", src.commands_csv);
    if (!t) return t.error();
    if (*t < src.t_start_s || *t > src.t_end_s) continue;
    auto vx = number(*cmds, i, "move_x", src.commands_csv);
    auto vy = number(*cmds, i, "move_y", src.commands_csv);
    auto w = number(*cmds, i, "move_w", src.commands_csv);
    if (!vx) return vx.error();
    if (!vy) return vy.error();
    if (!w) return w.error();
    const double tr = *t - src.t_start_s;
    if (!spec.commands.empty() && !(tr > spec.commands.back().t_s)) continue;  // duplicate timestamps: keep first
    spec.commands.push_back({tr, *vx, *vy, *w});
  }
  const size_t team_col = poses->columns.at("team");
  for (size_t i = 0; i < poses->rows.size(); ++i) {
    if (team_col >= poses->rows[i].size() || poses->rows[i][team_col] != src.team) continue;
    auto id = number(*poses, i, "robot_id", src.poses_csv);
    if (!id) return id.error();
    if (static_cast<int>(*id) != src.robot_id) continue;
    auto t = number(*poses, i, "timestamp", src.poses_csv);
    if (!t) return t.error();
    if (*t < src.t_start_s || *t > src.t_end_s) continue;
    auto x = number(*poses, i, "position_x", src.poses_csv);
    auto y = number(*poses, i, "position_y", src.poses_csv);
    auto th = number(*poses, i, "position_w", src.poses_csv);
    if (!x) return x.error();
    if (!y) return y.error();
    if (!th) return th.error();
    const double tr = *t - src.t_start_s;
    if (!spec.recorded_poses.empty() && !(tr > spec.recorded_poses.back().t_s)) continue;
    spec.recorded_poses.push_back({tr, Vec2(*x, *y) * 1e-3, *th});
  }
  if (spec.commands.size() < 10) {
    return Error{src.commands_csv + ": fewer than 10 commands for robot " + std::to_string(src.robot_id) +
                 " in the window"};
  }
  if (spec.recorded_poses.size() < 10) {
    return Error{src.poses_csv + ": fewer than 10 poses for robot " + std::to_string(src.robot_id) + " (" + src.team +
                 ") in the window"};
  }
  spec.kind = ScenarioKind::kCommands;
  spec.hold = true;
  spec.start_pos_m = spec.recorded_poses.front().pos_m;
  spec.start_theta_rad = spec.recorded_poses.front().theta_rad;
  spec.duration_s = src.t_end_s - src.t_start_s;
  return Ok{};
}

}  // namespace kickscope::sim
