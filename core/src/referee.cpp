// Names of referee enums (the protobuf enum value names) and small referee helpers.
#include "kickscope/core/referee.h"

#include <array>
#include <cstdio>

namespace kickscope {

namespace {
constexpr std::array<std::string_view, 14> kStageNames = {
    "NORMAL_FIRST_HALF_PRE",  "NORMAL_FIRST_HALF",  "NORMAL_HALF_TIME",
    "NORMAL_SECOND_HALF_PRE", "NORMAL_SECOND_HALF", "EXTRA_TIME_BREAK",
    "EXTRA_FIRST_HALF_PRE",   "EXTRA_FIRST_HALF",   "EXTRA_HALF_TIME",
    "EXTRA_SECOND_HALF_PRE",  "EXTRA_SECOND_HALF",  "PENALTY_SHOOTOUT_BREAK",
    "PENALTY_SHOOTOUT",       "POST_GAME",
};
constexpr std::array<std::string_view, 18> kCommandNames = {
    "HALT",
    "STOP",
    "NORMAL_START",
    "FORCE_START",
    "PREPARE_KICKOFF_YELLOW",
    "PREPARE_KICKOFF_BLUE",
    "PREPARE_PENALTY_YELLOW",
    "PREPARE_PENALTY_BLUE",
    "DIRECT_FREE_YELLOW",
    "DIRECT_FREE_BLUE",
    "INDIRECT_FREE_YELLOW",
    "INDIRECT_FREE_BLUE",
    "TIMEOUT_YELLOW",
    "TIMEOUT_BLUE",
    "GOAL_YELLOW",
    "GOAL_BLUE",
    "BALL_PLACEMENT_YELLOW",
    "BALL_PLACEMENT_BLUE",
};
// Indexed by GameEventType value; "" where the schema defines no value (4).
constexpr std::array<std::string_view, 49> kGameEventNames = {
    "UNKNOWN_GAME_EVENT_TYPE",
    "PREPARED",
    "NO_PROGRESS_IN_GAME",
    "PLACEMENT_FAILED",
    "",
    "PLACEMENT_SUCCEEDED",
    "BALL_LEFT_FIELD_TOUCH_LINE",
    "BALL_LEFT_FIELD_GOAL_LINE",
    "GOAL",
    "INDIRECT_GOAL",
    "CHIPPED_GOAL",
    "AIMLESS_KICK",
    "KICK_TIMEOUT",
    "KEEPER_HELD_BALL",
    "ATTACKER_DOUBLE_TOUCHED_BALL",
    "ATTACKER_TOUCHED_BALL_IN_DEFENSE_AREA",
    "ATTACKER_TOUCHED_OPPONENT_IN_DEFENSE_AREA",
    "BOT_DRIBBLED_BALL_TOO_FAR",
    "BOT_KICKED_BALL_TOO_FAST",
    "ATTACKER_TOO_CLOSE_TO_DEFENSE_AREA",
    "BOT_INTERFERED_PLACEMENT",
    "BOT_CRASH_DRAWN",
    "BOT_CRASH_UNIQUE",
    "BOT_CRASH_UNIQUE_SKIPPED",
    "BOT_PUSHED_BOT",
    "BOT_PUSHED_BOT_SKIPPED",
    "BOT_HELD_BALL_DELIBERATELY",
    "BOT_TIPPED_OVER",
    "BOT_TOO_FAST_IN_STOP",
    "DEFENDER_TOO_CLOSE_TO_KICK_POINT",
    "DEFENDER_IN_DEFENSE_AREA_PARTIALLY",
    "DEFENDER_IN_DEFENSE_AREA",
    "MULTIPLE_CARDS",
    "MULTIPLE_PLACEMENT_FAILURES",
    "MULTIPLE_FOULS",
    "UNSPORTING_BEHAVIOR_MINOR",
    "UNSPORTING_BEHAVIOR_MAJOR",
    "BOT_SUBSTITUTION",
    "TOO_MANY_ROBOTS",
    "POSSIBLE_GOAL",
    "ATTACKER_TOUCHED_OPPONENT_IN_DEFENSE_AREA_SKIPPED",
    "BOUNDARY_CROSSING",
    "INVALID_GOAL",
    "PENALTY_KICK_FAILED",
    "CHALLENGE_FLAG",
    "EMERGENCY_STOP",
    "CHALLENGE_FLAG_HANDLED",
    "BOT_DROPPED_PARTS",
    "EXCESSIVE_BOT_SUBSTITUTION",
};
}  // namespace

bool is_known(Stage stage) {
  const auto v = static_cast<int32_t>(stage);
  return v >= 0 && v < static_cast<int32_t>(kStageNames.size());
}
bool is_known(Command command) {
  const auto v = static_cast<int32_t>(command);
  return v >= 0 && v < static_cast<int32_t>(kCommandNames.size());
}
bool is_known(GameEventType type) {
  const auto v = static_cast<int32_t>(type);
  return v >= 0 && v < static_cast<int32_t>(kGameEventNames.size()) && !kGameEventNames[static_cast<size_t>(v)].empty();
}

std::string_view to_string(Stage stage) {
  return is_known(stage) ? kStageNames[static_cast<size_t>(stage)] : "UNKNOWN_STAGE";
}
std::string_view to_string(Command command) {
  return is_known(command) ? kCommandNames[static_cast<size_t>(command)] : "UNKNOWN_COMMAND";
}
std::string_view to_string(GameEventType type) {
  return is_known(type) ? kGameEventNames[static_cast<size_t>(type)] : "UNKNOWN_GAME_EVENT_TYPE";
}

TeamColor command_team(Command command) {
  switch (command) {
    case Command::kPrepareKickoffYellow:
    case Command::kPreparePenaltyYellow:
    case Command::kDirectFreeYellow:
    case Command::kIndirectFreeYellow:
    case Command::kTimeoutYellow:
    case Command::kGoalYellow:
    case Command::kBallPlacementYellow:
      return TeamColor::kYellow;
    case Command::kPrepareKickoffBlue:
    case Command::kPreparePenaltyBlue:
    case Command::kDirectFreeBlue:
    case Command::kIndirectFreeBlue:
    case Command::kTimeoutBlue:
    case Command::kGoalBlue:
    case Command::kBallPlacementBlue:
      return TeamColor::kBlue;
    default:
      return TeamColor::kUnknown;
  }
}

std::string game_event_key(const GameEvent& e) {
  if (e.id && !e.id->empty()) return "id:" + *e.id;
  char buf[160];
  std::snprintf(buf, sizeof buf, "%d|%.6f|%d|%d|%.3f|%.3f", static_cast<int>(e.type), e.created_t_s.value_or(-1.0),
                static_cast<int>(e.by_team), e.by_bot ? static_cast<int>(*e.by_bot) : -1,
                e.location_m ? e.location_m->x() : 1e9, e.location_m ? e.location_m->y() : 1e9);
  return buf;
}

std::string_view to_string(TeamColor team) {
  switch (team) {
    case TeamColor::kYellow:
      return "yellow";
    case TeamColor::kBlue:
      return "blue";
    default:
      return "unknown";
  }
}

}  // namespace kickscope
