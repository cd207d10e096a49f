// Referee state as the SSL game controller sends it (Referee message, type 3), in SI units.
//
// Enum values equal the protobuf enum values (docs/formats.md, Referee and Game events).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "kickscope/core/world.h"

namespace kickscope {

enum class Stage : int32_t {
  kNormalFirstHalfPre = 0,
  kNormalFirstHalf = 1,
  kNormalHalfTime = 2,
  kNormalSecondHalfPre = 3,
  kNormalSecondHalf = 4,
  kExtraTimeBreak = 5,
  kExtraFirstHalfPre = 6,
  kExtraFirstHalf = 7,
  kExtraHalfTime = 8,
  kExtraSecondHalfPre = 9,
  kExtraSecondHalf = 10,
  kPenaltyShootoutBreak = 11,
  kPenaltyShootout = 12,
  kPostGame = 13,
};

enum class Command : int32_t {
  kHalt = 0,
  kStop = 1,
  kNormalStart = 2,
  kForceStart = 3,
  kPrepareKickoffYellow = 4,
  kPrepareKickoffBlue = 5,
  kPreparePenaltyYellow = 6,
  kPreparePenaltyBlue = 7,
  kDirectFreeYellow = 8,
  kDirectFreeBlue = 9,
  kIndirectFreeYellow = 10,
  kIndirectFreeBlue = 11,
  kTimeoutYellow = 12,
  kTimeoutBlue = 13,
  kGoalYellow = 14,
  kGoalBlue = 15,
  kBallPlacementYellow = 16,
  kBallPlacementBlue = 17,
};

/// Game event types (GameEvent.Type). The protobuf oneof field numbers differ for some; see importers.
enum class GameEventType : int32_t {
  kUnknown = 0,
  kPrepared = 1,
  kNoProgressInGame = 2,
  kPlacementFailed = 3,
  kPlacementSucceeded = 5,
  kBallLeftFieldTouchLine = 6,
  kBallLeftFieldGoalLine = 7,
  kGoal = 8,
  kIndirectGoal = 9,
  kChippedGoal = 10,
  kAimlessKick = 11,
  kKickTimeout = 12,
  kKeeperHeldBall = 13,
  kAttackerDoubleTouchedBall = 14,
  kAttackerTouchedBallInDefenseArea = 15,
  kAttackerTouchedOpponentInDefenseArea = 16,
  kBotDribbledBallTooFar = 17,
  kBotKickedBallTooFast = 18,
  kAttackerTooCloseToDefenseArea = 19,
  kBotInterferedPlacement = 20,
  kBotCrashDrawn = 21,
  kBotCrashUnique = 22,
  kBotCrashUniqueSkipped = 23,
  kBotPushedBot = 24,
  kBotPushedBotSkipped = 25,
  kBotHeldBallDeliberately = 26,
  kBotTippedOver = 27,
  kBotTooFastInStop = 28,
  kDefenderTooCloseToKickPoint = 29,
  kDefenderInDefenseAreaPartially = 30,
  kDefenderInDefenseArea = 31,
  kMultipleCards = 32,
  kMultiplePlacementFailures = 33,
  kMultipleFouls = 34,
  kUnsportingBehaviorMinor = 35,
  kUnsportingBehaviorMajor = 36,
  kBotSubstitution = 37,
  kTooManyRobots = 38,
  kPossibleGoal = 39,
  kAttackerTouchedOpponentInDefenseAreaSkipped = 40,
  kBoundaryCrossing = 41,
  kInvalidGoal = 42,
  kPenaltyKickFailed = 43,
  kChallengeFlag = 44,
  kEmergencyStop = 45,
  kChallengeFlagHandled = 46,
  kBotDroppedParts = 47,
  kExcessiveBotSubstitution = 48,
};

std::string_view to_string(Stage stage);
std::string_view to_string(Command command);
std::string_view to_string(GameEventType type);
/// True for enum values that the protobuf schema defines.
bool is_known(Stage stage);
bool is_known(Command command);
bool is_known(GameEventType type);

/// The team a command is for (kUnknown for HALT, STOP, NORMAL_START, FORCE_START).
TeamColor command_team(Command command);

/// A game event, with the payload fields analyses use. Locations in metres, speeds m/s, durations s.
struct GameEvent {
  std::optional<std::string> id;
  GameEventType type = GameEventType::kUnknown;
  std::vector<std::string> origin;
  std::optional<double> created_t_s;  ///< Unix seconds
  TeamColor by_team = TeamColor::kUnknown;
  std::optional<uint32_t> by_bot;         ///< by_bot, kicking_bot, violator, bot_yellow
  std::optional<uint32_t> other_bot;      ///< victim, bot_blue
  std::optional<TeamColor> kicking_team;  ///< Goal events (differs from by_team for own goals)
  std::optional<Vec2> location_m;
  std::optional<Vec2> kick_location_m;  ///< Goal / AimlessKick kick location, or ball location
  std::optional<Vec2> end_location_m;   ///< BotDribbledBallTooFar end
  std::optional<double> speed_mps;      ///< crash speed, initial ball speed, bot speed
  std::optional<double> distance_m;
  std::optional<double> duration_s;  ///< time taken / held / no progress
  std::optional<double> max_ball_height_m;
  std::optional<std::string> message;  ///< reason / message strings
  bool operator==(const GameEvent&) const = default;
};

/// The deduplication key of a game event (the controller repeats every event in many consecutive packets): its id
/// when present, else type + creation time + team + bot + location.
std::string game_event_key(const GameEvent& event);

/// TeamInfo; times converted from microseconds to seconds.
struct TeamInfo {
  std::string name;
  uint32_t score = 0;
  uint32_t red_cards = 0;
  std::vector<double> yellow_card_times_s;
  uint32_t yellow_cards = 0;
  uint32_t timeouts = 0;
  double timeout_time_s = 0.0;
  uint32_t goalkeeper = 0;
  std::optional<uint32_t> foul_counter;
  std::optional<uint32_t> ball_placement_failures;
  std::optional<bool> can_place_ball;
  std::optional<uint32_t> max_allowed_bots;
  std::optional<bool> bot_substitution_intent;
  std::optional<bool> ball_placement_failures_reached;
  std::optional<bool> bot_substitution_allowed;
  std::optional<uint32_t> bot_substitutions_left;
  bool operator==(const TeamInfo&) const = default;
};

/// One Referee packet.
struct RefereeMessage {
  double packet_t_s = 0.0;  ///< Unix seconds
  Stage stage = Stage::kNormalFirstHalfPre;
  std::optional<double> stage_time_left_s;
  Command command = Command::kHalt;
  uint32_t command_counter = 0;
  double command_t_s = 0.0;
  TeamInfo yellow;
  TeamInfo blue;
  std::optional<Vec2> designated_position_m;
  std::optional<bool> blue_team_on_positive_half;  ///< true: blue defends the +x goal
  std::optional<Command> next_command;
  std::optional<double> current_action_time_remaining_s;
  std::vector<GameEvent> game_events;
  std::optional<std::string> source_identifier;
  std::optional<int32_t> match_type;
  std::optional<std::string> status_message;
  bool operator==(const RefereeMessage&) const = default;

  const TeamInfo& team(TeamColor c) const { return c == TeamColor::kBlue ? blue : yellow; }
};

}  // namespace kickscope
