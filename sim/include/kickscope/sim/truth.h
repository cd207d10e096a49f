// Ground truth of a simulated match: touches, kicks with intent, passes (with the true offside situation),
// shots with outcome, goals, ball out, possession changes and referee commands, written as JSON lines.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "kickscope/core/field.h"
#include "kickscope/core/referee.h"
#include "kickscope/core/result.h"
#include "kickscope/core/world.h"

namespace kickscope::sim {

/// What the kicking robot meant (from the team AI's RobotIntent::action).
enum class KickIntent : uint8_t { kOther, kPass, kShot, kClear };

std::string_view to_string(KickIntent intent);

/// A robot's position at the moment of a kick (for the offside truth).
struct RobotSnapshot {
  TeamColor team = TeamColor::kUnknown;
  uint32_t id = 0;
  Vec2 pos_m = Vec2::Zero();
};

struct KickInfo {
  double t_s = 0.0;  ///< Unix seconds
  TeamColor team = TeamColor::kUnknown;
  uint32_t robot = 0;
  Vec2 pos_m = Vec2::Zero();  ///< ball position at the kick
  Vec2 vel_mps = Vec2::Zero();
  double vz_mps = 0.0;
  KickIntent intent = KickIntent::kOther;
  std::optional<uint32_t> target_robot;  ///< pass receiver the kicker aimed at
  std::optional<Vec2> target_m;
  int attack_sign = 1;  ///< +1: the kicking team attacks the goal at +x
  uint32_t opponent_keeper = 0;
  std::vector<RobotSnapshot> robots;  ///< every robot at the kick
};

/// Counts over a whole match.
struct TruthCounts {
  uint32_t touches = 0;
  uint32_t kicks = 0;
  uint32_t passes = 0;  ///< kicks with pass intent
  uint32_t passes_completed = 0;
  uint32_t interceptions = 0;  ///< a kick's next touch by the other team
  uint32_t steals = 0;         ///< possession taken without a kick in between
  uint32_t possession_changes = 0;
  uint32_t shots = 0;
  uint32_t shots_on_target = 0;  ///< goal or saved (a wide shot the keeper touched is wide)
  uint32_t goals = 0;
  uint32_t ball_outs = 0;
  uint32_t offside_passes = 0;  ///< completed passes whose receiver was offside at the kick
  uint32_t referee_commands = 0;
};

/// A kick's straight path against the shot definition (docs/analysis.md, Ground truth): where it crosses the
/// attacked goal line (field y; none when it heads away), and, when the ball model still gets it there at 3 m/s or
/// faster, whether that is between the posts plus 0.3 m (`aimed`) or beyond that up to 1.5 m past a post
/// (`past_post`: a wide shot unless a teammate receives it first).
struct ShotPath {
  std::optional<double> goal_line_y;
  bool aimed = false;
  bool past_post = false;
};
ShotPath shot_path(const KickInfo& kick, double half_length_m, double goal_width_m);

/// Collects ground-truth events in time order of occurrence and writes them sorted by their time "t".
class TruthRecorder {
 public:
  /// `half_length_m` locates the halves for the offside test and the goal lines; `goal_width_m` the posts (the
  /// "aimed" flag of shots).
  explicit TruthRecorder(double half_length_m, double goal_width_m = 1.0);

  /// Whether the game is live (NORMAL_START, FORCE_START, free kicks). Touches while it is not (ball placement,
  /// STOP) are written with "live": false and change neither possession nor passes; kicks are not counted.
  void set_live(bool live) { live_ = live; }
  void touch(double t_s, TeamColor team, uint32_t robot, const Vec2& pos_m);
  void kick(const KickInfo& kick);
  /// `scoring` is the team credited; `kicking` / `bot` the last kicker.
  void goal(double t_s, TeamColor scoring, TeamColor kicking, std::optional<uint32_t> bot, const Vec2& pos_m,
            std::optional<Vec2> kick_pos_m);
  void ball_out(double t_s, bool goal_line, TeamColor last_touch, const Vec2& pos_m);
  /// The ball came to rest (or play was stopped) while a kick was unresolved.
  void ball_stopped(double t_s, const Vec2& pos_m);
  /// The ball at the end of a physics step (`free`: no robot touches or holds it). A kick that met another robot
  /// within one ball diameter is smothered unless the ball, free of the robots within 45 ms of the kick, moves on
  /// along the kick's direction (deflected on: a change of ball velocity the cameras see).
  void ball_step(double t_s, const Vec2& vel_mps, bool free);
  /// The kicker's own dribbler caught the ball it kicked before the ball ever left the kicker (contact unbroken
  /// since the kick): the ball never left the place where it sat, and the pending kick, if it is that robot's, is
  /// smothered (no change of ball velocity a camera can see).
  void kicker_caught(TeamColor team, uint32_t robot);
  /// Whether `ball_step` has a smothered kick to settle (the simulator skips the call otherwise).
  bool settling_smothered() const { return smothered_.has_value(); }
  void referee_command(double t_s, Command command, uint32_t counter, Stage stage);
  void stage(double t_s, Stage stage);
  void game_event(double t_s, const GameEvent& event);
  /// Play stops (STOP/HALT): unresolved kicks end as stopped, possession is reset.
  void play_stopped(double t_s, const Vec2& ball_pos_m);
  /// The timing of the command link (seconds; loss a probability) and of the cameras: `camera_delay_s` is the
  /// age of the state a detection shows at its capture time (negative: the state is newer than its stamp).
  void timing(double t_s, double link_latency_s, double link_jitter_s, double link_loss, double camera_delay_s);

  const TruthCounts& counts() const { return counts_; }
  /// The events as JSON lines sorted by "t" (stable), one event per line.
  std::string to_jsonl() const;
  size_t size() const { return events_.size(); }

 private:
  struct Event {
    double t_s;
    std::string json;
  };
  void resolve_kick(double t_s, const std::string& outcome, std::optional<RobotSnapshot> toucher, const Vec2& pos_m);
  void push(double t_s, std::string json) { events_.push_back(Event{t_s, std::move(json)}); }
  /// A kick marked smothered whose ball has not yet been seen free: its lines are those from `events_[kick_line]`
  /// on that say "smothered" (any later kick settles it first).
  struct Smothered {
    double kick_t_s;
    Vec2 kick_vel_mps;
    size_t kick_line;
  };

  double half_length_m_;
  double goal_width_m_;
  std::vector<Event> events_;
  std::optional<KickInfo> pending_;
  size_t pending_event_ = 0;      ///< index into events_ of the pending kick's line
  bool pending_caught_ = false;   ///< the pending kick's ball was caught again by its kicker (kicker_caught)
  bool pending_attempt_ = false;  ///< the pending kick is meant as a shot or is one by its path (shot_path)
  std::optional<Smothered> smothered_;
  /// The last shot whose first touch was a defender's, while no robot of its team has touched the ball and no
  /// robot has kicked it since: a goal of its team then is that shot's goal, deflected in by the defender (the
  /// game controller credits the goal to the shot's kicker, and the cameras see the shot, the defender's touch and
  /// the ball in the goal; docs/analysis.md, Ground truth).
  struct DeflectedShot {
    TeamColor team;
    uint32_t robot;
    size_t shot_line;  ///< index into events_ of its shot line
  };
  std::optional<DeflectedShot> deflected_shot_;
  TeamColor possession_ = TeamColor::kUnknown;
  bool live_ = false;
  TruthCounts counts_;
};

/// Writes `text` to `path` through a temporary file in the same folder renamed into place (no half files).
Status write_file_atomically(const std::string& path, const std::string& text);

}  // namespace kickscope::sim
