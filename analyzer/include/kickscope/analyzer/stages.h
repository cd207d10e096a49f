// The event analysis as typed stages: from the raw events of MatchAnalyzer's streaming detectors to goals, shots,
// passes, offside decisions, possession phases and attack starts, composed in order by analyze() (the rules:
// docs/analysis.md, "Event stages"; KIKS 2024 TDP section 4).
//
// Every stage is a free function of const inputs that returns a new value; no stage changes another's output.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "kickscope/analyzer/config.h"
#include "kickscope/analyzer/events.h"

namespace kickscope::analysis {

/// The ball leaving the playing area (crossing point on the line, interpolated).
struct BallOut {
  double t_s = 0.0;
  Vec2 pos_m = Vec2::Zero();
  int side = 0;  ///< +1 / -1: over the goal line at +x / -x; 0: over a touch line
  bool between_posts = false;
};

/// The ball inside the third next to the goal on `side` (+1: x > length/6) from t_enter_s to t_exit_s.
struct ThirdVisit {
  int side = 0;
  double t_enter_s = 0.0;
  double t_exit_s = 0.0;
};

/// A change of TeamInfo.score.
struct ScoreChange {
  double t_s = 0.0;
  TeamColor team = TeamColor::kUnknown;
  int delta = 0;  ///< +1 per goal, -1 per revoked goal
};

/// A change of the referee's blue_team_on_positive_half.
struct SidesChange {
  double t_s = 0.0;
  bool blue_on_positive_half = false;
};

/// A change of TeamInfo.goalkeeper.
struct GoalkeeperChange {
  double t_s = 0.0;
  TeamColor team = TeamColor::kUnknown;
  uint32_t id = 0;
};

/// Everything the streaming detectors hand to the stages, each list in time order; all lists are small (per
/// event).
struct RawEvents {
  std::vector<Kick> kicks;  ///< attack_dir not yet set (see orient_kicks)
  std::vector<Touch> touches;
  std::vector<BallOut> outs;
  std::vector<ThirdVisit> visits;
  std::vector<ScoreChange> scores;
  std::vector<SidesChange> sides;
  std::vector<GoalkeeperChange> goalkeepers;
  std::vector<RefereeCommandEvent> commands;
  std::vector<GameEventRecord> game_events;
  /// Sides inferred from where the teams' robots were when the referee never said (true: blue at +x).
  bool inferred_blue_on_positive_half = false;
  bool have_referee = false;
  /// The latest analysed time (s): the possession phase still open there ends with the match.
  double t_last_s = 0.0;
};

/// Attack direction of `team` at t_s (+1: attacks the goal at +x): by the last sides change at or before t_s
/// (before the first change: that change), by the inferred sides without any.
int attack_dir(const RawEvents& raw, TeamColor team, double t_s);

/// True for commands after which the ball is in play.
bool is_running_command(Command command);

/// Whether the ball is in play at t_s: the last referee command at or before t_s is a running one (always
/// without a referee).
bool running_at(const RawEvents& raw, double t_s);

/// A robot's contact with the ball in running play, from a touch or a kick.
struct Contact {
  double t_s = 0.0;
  double t_end_s = 0.0;
  TeamColor team = TeamColor::kUnknown;
  uint32_t id = 0;
  Vec2 pos_m = Vec2::Zero();
  bool strong = false;         ///< a kick or a controlled touch: enough to take possession at once
  std::optional<size_t> kick;  ///< index into the kicks, for a kick
  bool operator==(const Contact&) const = default;
};

/// The kicks that are shots or passes; passes without offside decisions (see decide_offside).
struct KickClassification {
  std::vector<Shot> shots;
  std::vector<Pass> passes;
};

/// The output of analyze(): the events of MatchResult that the stages make.
struct MatchEvents {
  std::vector<Kick> kicks;
  std::vector<Goal> goals;
  std::vector<Shot> shots;
  std::vector<Pass> passes;
  std::vector<Possession> possessions;
  std::vector<AttackStart> attack_starts;
};

// The stages, in the order analyze() runs them.

/// 1. The kicks with their team's attack direction at the kick (kicks of no known team keep theirs).
std::vector<Kick> orient_kicks(const RawEvents& raw);

/// 2. Touches and kicks by a known robot during running play, in time order. A touch is strong when controlled
/// or lasting `possession_gain_s`; a kick always is.
std::vector<Contact> collect_contacts(const RawEvents& raw, const EventConfig& config);

/// 3. Goals from the score changes: each increment a goal, each decrement revokes the team's last goal; the
/// scoring kick is the one nearest the GOAL game event's kick location, else the team's last kick, within
/// `goal_match_window_s` before the ball went in (the last crossing of the attacked goal line between the posts).
std::vector<Goal> match_goals(const RawEvents& raw, const EventConfig& config);

/// 4. Shots and passes among the kicks (from orient_kicks) in running play by a known team: a shot scored (an
/// unrevoked goal of `goals` credited to the kicking team) or heads into the goal; a pass reaches a teammate or is
/// aimed at one. The fate of a kick is the first contact after it, a ball out or a stoppage.
KickClassification classify_kicks(const std::vector<Kick>& kicks, const std::vector<Contact>& contacts,
                                  const std::vector<Goal>& goals, const RawEvents& raw, const FieldGeometry& field,
                                  const EventConfig& config);

/// 5. The passes with an offside decision at each completed one whose receiver and at least two defenders were
/// tracked at the kick (`kicks`: the kicks of classify_kicks, with attack directions).
std::vector<Pass> decide_offside(const std::vector<Pass>& passes, const std::vector<Kick>& kicks);

/// 6. Possession phases from the contacts and referee commands, each with whether the ball visited its team's
/// attacking third (raw.visits) and whether the team shot (`shots`) during it; the last open one ends at
/// raw.t_last_s.
std::vector<Possession> detect_possessions(const std::vector<Contact>& contacts, const std::vector<Shot>& shots,
                                           const RawEvents& raw);

/// 7. Where each possession phase that reached the attacking third or ended in a shot began, with its zone.
std::vector<AttackStart> find_attack_starts(const std::vector<Possession>& possessions, const RawEvents& raw,
                                            const FieldGeometry& field);

/// The whole event analysis: stages 1 to 7 in order. `field`: the geometry in use at the end of the log.
MatchEvents analyze(const RawEvents& raw, const AnalysisConfig& config, const FieldGeometry& field);

}  // namespace kickscope::analysis
