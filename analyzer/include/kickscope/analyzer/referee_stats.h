// Referee-level match statistics from the referee stream alone: game phases cut at every new command, and per
// team and per match the figures of the league's ssl-match-stats tool (docs/formats.md, Referee statistics),
// plus time per command type with HALT for robot substitution on its own line (KIKS 2024 TDP section 4,
// docs/sources.md).
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_set>
#include <vector>

#include "kickscope/core/referee.h"

namespace kickscope::analysis {

/// The game controller's grouping of game events (the comment blocks of ssl_gc_game_event.proto).
enum class EventCategory : uint8_t {
  kBallOut,            ///< ball left the field (touch line, goal line, aimless kick)
  kStoppingFoul,       ///< fouls that stop the game
  kNonStoppingFoul,    ///< fouls during running play that do not stop it
  kFoulBallOutOfPlay,  ///< fouls while the ball is out of play
  kGoal,               ///< possible goal, goal, invalid goal
  kOther,              ///< placement results, substitutions, cards, challenges, ...
};
std::string_view to_string(EventCategory c);
EventCategory category_of(GameEventType type);
inline bool is_foul(EventCategory c) {
  return c == EventCategory::kStoppingFoul || c == EventCategory::kNonStoppingFoul ||
         c == EventCategory::kFoulBallOutOfPlay;
}

/// Command groups that time is accounted to.
enum class CommandGroup : uint8_t {
  kRunning,  ///< NORMAL_START, FORCE_START
  kStop,
  kHalt,  ///< HALT not caused by a robot substitution
  kHaltSubstitution,
  kBallPlacement,
  /// DIRECT_FREE_*, INDIRECT_FREE_*: the game controller sends no new command when the kick is taken, so this
  /// includes the running play after it until the next stoppage (as NORMAL_START does after a kick-off).
  kFreeKick,
  kKickoff,  ///< PREPARE_KICKOFF_*
  kPenalty,  ///< PREPARE_PENALTY_*
  kTimeout,
  kCount,
};
std::string_view to_string(CommandGroup g);
inline constexpr size_t kCommandGroups = static_cast<size_t>(CommandGroup::kCount);

/// One game phase: from a new referee command (or stage) to the next; GOAL_* commands do not cut phases.
struct GamePhase {
  Stage stage = Stage::kNormalFirstHalfPre;
  Command command = Command::kHalt;
  TeamColor for_team = TeamColor::kUnknown;  ///< the team the command is for
  double start_t_s = 0.0;                    ///< Unix s (the command's timestamp)
  double duration_s = 0.0;
  bool robot_substitution = false;  ///< a HALT for a robot substitution
  std::vector<GameEvent> events;    ///< events first seen during the phase (deduplicated)
};

struct TeamRefereeStats {
  std::string name;
  uint32_t goals = 0;                    ///< final TeamInfo.score (normal + extra time)
  uint32_t goals_in_log = 0;             ///< score increments seen in this log, minus revoked goals
  uint32_t goals_revoked = 0;            ///< score decrements
  uint32_t conceded_goals = 0;           ///< the other team's goals
  uint32_t fouls = 0;                    ///< foul events by this team (the three foul categories), deduplicated
  std::optional<uint32_t> foul_counter;  ///< TeamInfo.foul_counter at the end, when sent
  std::map<GameEventType, uint32_t> fouls_by_type;
  std::array<uint32_t, 6> events_by_category{};  ///< indexed by EventCategory
  uint32_t yellow_cards = 0;                     ///< TeamInfo.yellow_cards at the end (total ever)
  uint32_t red_cards = 0;
  uint32_t max_active_yellow_cards = 0;
  uint32_t timeouts_taken = 0;          ///< TIMEOUT_* phases
  uint32_t timeouts_left = 0;           ///< TeamInfo.timeouts at the end
  double timeout_time_s = 0.0;          ///< time in TIMEOUT_* phases
  uint32_t penalty_shots = 0;           ///< PREPARE_PENALTY_* phases
  uint32_t penalty_goals = 0;           ///< penalties followed by a goal of the team before the next set piece
  uint32_t ball_placements = 0;         ///< BALL_PLACEMENT_* phases
  uint32_t ball_placements_failed = 0;  ///< PLACEMENT_FAILED events
  double ball_placement_time_s = 0.0;
};

struct RefereeStats {
  uint64_t packets = 0;
  uint64_t repeated_packets = 0;  ///< packets that repeat the current command (no new phase)
  std::optional<double> start_t_s;
  std::optional<double> end_t_s;
  double duration_s = 0.0;        ///< first to last referee packet, gaps in the data left out
  double playing_time_s = 0.0;    ///< time in playing stages (halves, extra halves, shoot-out)
  bool starts_mid_match = false;  ///< the first stage seen is not NORMAL_FIRST_HALF_PRE
  bool extra_time = false;
  bool shootout = false;
  std::vector<Stage> stages;  ///< in the order first seen
  std::vector<GamePhase> phases;
  TeamRefereeStats yellow;
  TeamRefereeStats blue;
  /// Time per command group within playing stages, and over the whole log.
  std::array<double, kCommandGroups> time_playing_s{};
  std::array<double, kCommandGroups> time_total_s{};

  const TeamRefereeStats& team(TeamColor c) const { return c == TeamColor::kBlue ? blue : yellow; }
};

bool is_playing_stage(Stage stage);
CommandGroup command_group(Command command, bool robot_substitution);

/// Builds RefereeStats from referee packets in log order; bounded memory apart from the phase list (one entry
/// per referee command, a few hundred per match).
class RefereeStatsBuilder {
 public:
  void add(const RefereeMessage& message);
  /// No data from `from_t_s` to `to_t_s` (a recording cut in windows): the current phase ends at `from_t_s`, the
  /// next packet starts a new one (counted as a new command only if its counter changed), and the gap counts
  /// towards no time.
  void gap(double from_t_s, double to_t_s);
  RefereeStats finish() const;

 private:
  void close_phase(double end_t_s);
  void on_new_command(const RefereeMessage& m, double start_t_s, bool new_command);
  void on_event(const GameEvent& e);

  RefereeStats s_;
  bool have_phase_ = false;
  bool after_gap_ = false;
  double gaps_s_ = 0.0;
  uint32_t counter_ = 0;
  double last_packet_t_s_ = 0.0;
  std::optional<uint32_t> first_yellow_score_, first_blue_score_;
  uint32_t last_yellow_score_ = 0, last_blue_score_ = 0;
  std::unordered_set<std::string> seen_events_;
  bool substitution_since_running_ = false;
  TeamColor pending_penalty_ = TeamColor::kUnknown;
};

}  // namespace kickscope::analysis
