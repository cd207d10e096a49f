// The robot_commands table (see robot_commands_db.h).
#include "kickscope/analyzer/robot_commands_db.h"

#include <string>

namespace kickscope::analysis {

Status store_robot_commands(MatchDatabase& db, int64_t match_id, const std::function<bool(RobotCommand&)>& next) {
  if (auto s = db.exec(std::string(robot_commands_sql())); !s) return s;
  if (auto s = db.exec("DELETE FROM robot_commands WHERE match_id NOT IN (SELECT id FROM matches) OR match_id = " +
                       std::to_string(match_id));
      !s) {
    return s;
  }
  auto st = db.prepare("INSERT INTO robot_commands VALUES (?,?,?,?,?,?,?,?,?,?)");
  if (!st) return st.error();
  Statement& q = *st;
  for (RobotCommand c; next(c);) {
    q.bind_int(1, match_id);
    q.bind_real(2, c.t_s);
    q.bind_text(3, to_string(c.team));
    q.bind_int(4, c.robot_id);
    for (int axis = 0; axis < 3; ++axis) q.bind_real(5 + axis, c.vel_local[axis]);
    q.bind_real(8, c.kick_speed_mps);
    q.bind_int(9, c.chip ? 1 : 0);
    q.bind_int(10, c.dribbler ? 1 : 0);
    const StepResult rc = q.step();
    q.reset();
    if (rc != StepResult::kDone) return Error{"robot commands: " + db.connection().sqlite_message()};
  }
  return Ok{};
}

}  // namespace kickscope::analysis
