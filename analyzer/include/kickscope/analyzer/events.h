// The results of a match analysis: kicks, touches, possession phases, passes, shots, goals, attack starts,
// offside decisions and samples, referee commands and game events. Positions in the SSL field frame (m).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "kickscope/core/field.h"
#include "kickscope/core/referee.h"
#include "kickscope/core/world.h"

namespace kickscope::analysis {

/// A robot position at one moment (kept with each kick for the offside decision).
struct RobotSnapshot {
  TeamColor team = TeamColor::kUnknown;
  uint32_t id = 0;
  Vec2 pos_m = Vec2::Zero();
  Vec2 vel_mps = Vec2::Zero();
  bool operator==(const RobotSnapshot&) const = default;
};

/// Zone of a position for the team attacking in `attack_dir` (KIKS 2024 TDP section 4.2 a): thirds DT/MT/AT,
/// the "Near" band level with the attacked defense area, lanes Left/Center/Right.
struct Zone {
  Third third = Third::kMiddle;
  Lane lane = Lane::kCenter;
  bool near = false;
  bool operator==(const Zone&) const = default;
};
Zone zone_of(const FieldGeometry& field, const Vec2& pos_m, int attack_dir);
/// "AT-Near-Center", "MT-Left", ...
std::string zone_name(const Zone& zone);

/// A change of ball velocity next to a robot that leaves the ball faster than the kick threshold.
struct Kick {
  double t_s = 0.0;                      ///< onset
  Vec2 pos_m = Vec2::Zero();             ///< ball at the onset
  TeamColor team = TeamColor::kUnknown;  ///< kUnknown when no robot was near (robots not tracked)
  std::optional<uint32_t> robot_id;
  double speed_mps = 0.0;    ///< initial ball speed
  Vec2 dir = Vec2::UnitX();  ///< unit direction of the ball after the kick
  bool chipped = false;
  /// A chip's vertical speed at the kick where a fit to its camera views measured it (speed_mps then the
  /// horizontal speed); 0 when not measured (a height seen in tracker packets only says "chipped").
  double chip_vz_mps = 0.0;
  /// Stopped or turned by a robot within two camera frames: the speed is a lower bound (one step between
  /// detections), the direction the kicker's heading when known.
  bool blocked = false;
  int attack_dir = 1;                 ///< of the kicking team at the kick (+1: attacks +x)
  std::vector<RobotSnapshot> robots;  ///< all tracked robots at the onset
  bool operator==(const Kick&) const = default;
};

/// A robot's contact with the ball: the ball came within the touch distance and changed velocity or was
/// controlled (slow next to the robot).
struct Touch {
  double t_start_s = 0.0;
  double t_end_s = 0.0;
  TeamColor team = TeamColor::kUnknown;
  uint32_t robot_id = 0;
  Vec2 pos_m = Vec2::Zero();  ///< ball at the start of the contact
  bool controlled = false;    ///< slow ball next to the robot for at least control_min_s
  bool operator==(const Touch&) const = default;
};

enum class StartCause : uint8_t { kWon, kKickOff, kFreeKick, kPenalty, kForceStart };
enum class EndCause : uint8_t { kLost, kStoppage, kMatchEnd };
std::string_view to_string(StartCause cause);
std::string_view to_string(EndCause cause);

/// A possession phase of one team.
struct Possession {
  TeamColor team = TeamColor::kUnknown;
  double t_start_s = 0.0;
  double t_end_s = 0.0;
  Vec2 start_pos_m = Vec2::Zero();
  StartCause cause = StartCause::kWon;
  EndCause end = EndCause::kLost;
  bool reached_attacking_third = false;
  bool ended_in_shot = false;
  bool operator==(const Possession&) const = default;
};

/// Where an attacking possession phase (reaching the attacking third or ending in a shot) began.
struct AttackStart {
  size_t possession = 0;  ///< index into MatchResult::possessions
  TeamColor team = TeamColor::kUnknown;
  double t_s = 0.0;
  Vec2 pos_m = Vec2::Zero();
  StartCause cause = StartCause::kWon;
  Zone zone;
  bool operator==(const AttackStart&) const = default;
};

/// Offside decision at a completed pass (KIKS 2024 TDP section 4.1 criteria 1-3). Lengths in the passing
/// team's attack frame (x grows towards the goal it attacks).
struct OffsideDecision {
  double line_x_m = 0.0;               ///< second-rearmost defender (goalkeeper counted)
  double receiver_x_m = 0.0;           ///< receiver at the kick
  double ball_x_m = 0.0;               ///< ball at the kick
  Vec2 receiver_pos_m = Vec2::Zero();  ///< receiver at the kick, field frame
  bool offside = false;
  bool operator==(const OffsideDecision&) const = default;
};

/// kRetouched: the kicker touched the ball again first.
enum class PassOutcome : uint8_t { kCompleted, kIntercepted, kUnreceived, kRetouched };
std::string_view to_string(PassOutcome outcome);

/// A kick that is not a shot and reached a teammate or was aimed at one, with its first receiver.
struct Pass {
  size_t kick = 0;  ///< index into MatchResult::kicks
  TeamColor team = TeamColor::kUnknown;
  uint32_t kicker_id = 0;
  PassOutcome outcome = PassOutcome::kUnreceived;
  TeamColor receiver_team = TeamColor::kUnknown;
  std::optional<uint32_t> receiver_id;
  std::optional<uint32_t> intended_receiver_id;  ///< the teammate the kick was aimed at, if any
  double t_receive_s = 0.0;
  Vec2 receive_pos_m = Vec2::Zero();
  std::optional<OffsideDecision> offside;  ///< completed passes only
  bool operator==(const Pass&) const = default;
};

/// kWide: the path missed the goal (docs/analysis.md, "Shots and passes"); kMissed: on target, neither scored
/// nor touched by a defender, nor out beside the goal (a stoppage, a teammate, the ball stopped short).
enum class ShotOutcome : uint8_t { kGoal, kSaved, kBlocked, kMissed, kWide };
std::string_view to_string(ShotOutcome outcome);

struct Shot {
  size_t kick = 0;
  TeamColor team = TeamColor::kUnknown;
  std::optional<uint32_t> robot_id;
  double t_s = 0.0;
  Vec2 pos_m = Vec2::Zero();  ///< the kick position
  double speed_mps = 0.0;
  ShotOutcome outcome = ShotOutcome::kMissed;
  Zone zone;
  bool operator==(const Shot&) const = default;
};

/// A goal from an increment of TeamInfo.score.
struct Goal {
  double t_s = 0.0;                      ///< when the score changed
  TeamColor team = TeamColor::kUnknown;  ///< the team credited
  std::optional<size_t> kick;            ///< the kick that scored
  std::optional<Vec2> kick_pos_m;        ///< GOAL game event's kick location, else the kick's
  bool revoked = false;                  ///< the score went back down later
  bool operator==(const Goal&) const = default;
};

/// A new referee command (command_counter changed).
struct RefereeCommandEvent {
  double t_s = 0.0;
  Command command = Command::kHalt;
  TeamColor team = TeamColor::kUnknown;
  Stage stage = Stage::kNormalFirstHalfPre;
  std::optional<Vec2> ball_pos_m;
  std::optional<Vec2> designated_pos_m;
  bool operator==(const RefereeCommandEvent&) const = default;
};

struct GameEventRecord {
  double t_s = 0.0;
  GameEvent event;
  bool operator==(const GameEventRecord&) const = default;
};

/// The defending team's offside line during running play.
struct OffsideSample {
  double t_s = 0.0;
  TeamColor defending = TeamColor::kUnknown;
  double line_x_m = 0.0;  ///< in the attackers' attack frame (x grows towards the defended goal)
  bool operator==(const OffsideSample&) const = default;
};

/// One object at a reduced rate (the ball has team kUnknown).
struct TrackedSample {
  double t_s = 0.0;
  TeamColor team = TeamColor::kUnknown;
  uint32_t id = 0;
  Vec2 pos_m = Vec2::Zero();
  Vec2 vel_mps = Vec2::Zero();
  bool operator==(const TrackedSample&) const = default;
};

struct MatchInfo {
  FieldKind field_kind = FieldKind::kSslDivisionB;
  std::string yellow_name;
  std::string blue_name;
  uint32_t yellow_score = 0;
  uint32_t blue_score = 0;
  double t_first_s = 0.0;
  double t_last_s = 0.0;
  double duration_s() const { return t_last_s - t_first_s; }
};

struct AnalysisStats {
  uint64_t detection_frames = 0;
  uint64_t referee_messages = 0;
  uint64_t tracked_frames = 0;
  uint64_t ball_estimates = 0;
  uint64_t ball_candidates_rejected = 0;
  /// Tracker or detection frames skipped because they lay more than 0.25 s before the latest analysed one of
  /// their kind (the log's clock went back), the time of that latest frame when it first happened, and the
  /// largest step back.
  uint64_t frames_back_in_time = 0;
  double first_step_back_t_s = 0.0;
  double largest_step_back_s = 0.0;
  /// Referee messages skipped because their packet time lay more than 0.25 s before the latest analysed one's.
  uint64_t referee_back_in_time = 0;
  /// Tracker or detection frames skipped because they lay more than 0.25 s after the latest analysed one of
  /// their kind and the next frame of that kind did not follow them (a single bad timestamp), the time of that
  /// latest frame when it first happened, and the largest such jump.
  uint64_t frames_far_ahead = 0;
  double first_far_ahead_t_s = 0.0;
  double largest_far_ahead_s = 0.0;
  /// Referee messages whose packet time lay far ahead in the same way: their content was used, their time was
  /// not taken as the referee's clock.
  uint64_t referee_far_ahead = 0;
};

struct MatchResult {
  MatchInfo info;
  AnalysisStats stats;
  std::vector<Kick> kicks;
  std::vector<Touch> touches;
  std::vector<Possession> possessions;
  std::vector<Pass> passes;
  std::vector<Shot> shots;
  std::vector<Goal> goals;
  std::vector<AttackStart> attack_starts;
  std::vector<OffsideSample> offside_samples;
  std::vector<RefereeCommandEvent> commands;
  std::vector<GameEventRecord> game_events;
  std::vector<TrackedSample> tracked;
};

}  // namespace kickscope::analysis
