// The robot_commands table (see robot_commands_db.h).
#include "kickscope/analyzer/robot_commands_db.h"

#include <sqlite3.h>

#include <string>

namespace kickscope::analysis {

namespace {

constexpr const char* kRobotCommandsSchema = R"sql(
CREATE TABLE IF NOT EXISTS robot_commands (
  match_id INTEGER, t_s REAL, team TEXT, robot_id INTEGER,
  vx_mps REAL, vy_mps REAL, omega_radps REAL, kick_speed_mps REAL, chip INTEGER, dribbler INTEGER);
CREATE INDEX IF NOT EXISTS robot_commands_robot ON robot_commands (match_id, team, robot_id, t_s);
)sql";

}  // namespace

Status store_robot_commands(MatchDatabase& db, int64_t match_id, const std::function<bool(RobotCommand&)>& next) {
  if (auto s = db.exec(kRobotCommandsSchema); !s) return s;
  if (auto s = db.exec("DELETE FROM robot_commands WHERE match_id NOT IN (SELECT id FROM matches) OR match_id = " +
                       std::to_string(match_id));
      !s) {
    return s;
  }
  auto st = db.prepare("INSERT INTO robot_commands VALUES (?,?,?,?,?,?,?,?,?,?)");
  if (!st) return st.error();
  sqlite3_stmt* q = st->get();
  for (RobotCommand c; next(c);) {
    const std::string team(to_string(c.team));
    sqlite3_bind_int64(q, 1, match_id);
    sqlite3_bind_double(q, 2, c.t_s);
    sqlite3_bind_text(q, 3, team.c_str(), static_cast<int>(team.size()), SQLITE_TRANSIENT);
    sqlite3_bind_int64(q, 4, c.robot_id);
    for (int axis = 0; axis < 3; ++axis) sqlite3_bind_double(q, 5 + axis, c.vel_local[axis]);
    sqlite3_bind_double(q, 8, c.kick_speed_mps);
    sqlite3_bind_int(q, 9, c.chip ? 1 : 0);
    sqlite3_bind_int(q, 10, c.dribbler ? 1 : 0);
    const int rc = sqlite3_step(q);
    sqlite3_reset(q);
    if (rc != SQLITE_DONE) return Error{"robot commands: " + std::string(sqlite3_errmsg(db.handle()))};
  }
  return Ok{};
}

}  // namespace kickscope::analysis
