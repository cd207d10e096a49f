// A simple SSL team AI in the no-heap style: roles, behaviours and kicks for up to 11 robots per team, one call
// per AI frame, deterministic for a given seed.
//
// Roles each tick: goalkeeper = the referee's keeper id, ball handler = the nearest other robot to the ball,
// the rest split into defenders (holding a line, which makes an offside line) and attackers (making runs
// behind the opponent defence). Referee situations are respected (HALT, STOP 0.5 m / slow, kick-off and
// free-kick positioning, ball placement by us).
#pragma once

#include <array>
#include <cstdint>

#include "kickscope/core/control/profile.h"
#include "kickscope/core/control/vec.h"
#include "kickscope/firmware/robot_controller.h"
#include "kickscope/firmware/skills.h"

namespace kickscope::firmware {

inline constexpr int kMaxTeamRobots = 11;

struct RobotView {
  int id = -1;
  Vec2f pos_m = Vec2f::Zero();
  float orientation_rad = 0.0f;
  Vec2f vel_mps = Vec2f::Zero();
  float omega_radps = 0.0f;
};

/// The referee situation from this team's point of view.
enum class GameSituation : uint8_t {
  kHalt,
  kStop,
  kOurKickoff,  ///< prepare (normal_start false) or taking it (true)
  kTheirKickoff,
  kOurFreeKick,  ///< direct or indirect
  kTheirFreeKick,
  kOurBallPlacement,  ///< bring the ball to placement_pos_m
  kTheirBallPlacement,
  kRunning,  ///< normal / forced start, ball in play
  kOurPenalty,
  kTheirPenalty,
};

struct WorldView {
  float t_s = 0.0f;
  std::array<RobotView, kMaxTeamRobots> own{};
  int num_own = 0;
  std::array<RobotView, kMaxTeamRobots> opponents{};
  int num_opponents = 0;
  Vec2f ball_pos_m = Vec2f::Zero();
  Vec2f ball_vel_mps = Vec2f::Zero();
  float field_half_length_m = 4.5f;
  float field_half_width_m = 3.0f;
  float goal_width_m = 1.0f;
  float defense_depth_m = 1.0f;
  float defense_width_m = 2.0f;
  int attack_sign = 1;  ///< +1: we attack the goal at +x (and defend the one at -x)
  GameSituation situation = GameSituation::kHalt;
  bool normal_start = false;  ///< kick-off / penalty: NORMAL_START given, the kicker may kick
  Vec2f placement_pos_m = Vec2f::Zero();
  int goalkeeper_id = 0;
};

enum class Role : uint8_t { kNone, kGoalkeeper, kBallHandler, kDefender, kAttacker };

/// Ground truth of what a robot is trying to do.
enum class Action : uint8_t { kNone, kMove, kPass, kShoot, kClear, kDribble, kIntercept, kKeep };

struct RobotIntent {
  int robot_id = -1;
  MotionCommand command;                 ///< LOCAL frame of the robot (converted with its orientation)
  Vec2f vel_global_mps = Vec2f::Zero();  ///< the same velocity in the field frame
  Role role = Role::kNone;
  Action action = Action::kNone;
  int target_robot_id = -1;        ///< receiver of a pass
  Vec2f target_m = Vec2f::Zero();  ///< pass receiver point, shot / clear target, or move target
};

struct TeamCommands {
  std::array<RobotIntent, kMaxTeamRobots> intents{};  ///< same order as WorldView::own
  int count = 0;
};

struct TeamAiConfig {
  uint32_t seed = 1u;
  control::ProfileLimits limits{3.0f, 3.0f};  ///< match limits, m/s^2, m/s
  float max_omega_radps = 6.0f;
  float robot_radius_m = 0.09f;
  float ball_radius_m = 0.0215f;
  float dribbler_front_m = 0.093f;  ///< centre to dribbler (TIGERs v2020)
  float stop_distance_m = 0.5f;     ///< STOP and opponent set pieces: distance to the ball
  float stop_speed_mps = 1.2f;      ///< below the 1.5 m/s STOP limit
  float ball_decel_mps2 = 0.4f;     ///< rolling ball deceleration for interception (sign ignored)
  float min_pass_mps = 2.0f, max_pass_mps = 4.0f;
  float min_shot_mps = 5.5f, max_shot_mps = 6.5f;
  float shot_range_m = 3.5f;  ///< shoot when the goal is closer than this
  float kick_angle_tol_rad = 0.12f;
};

class TeamAi {
 public:
  explicit TeamAi(const TeamAiConfig& config);

  /// Decides every own robot's intent for this frame. The returned reference stays valid until the next call.
  const TeamCommands& tick(const WorldView& world);

  const TeamCommands& commands() const { return commands_; }
  const TeamAiConfig& config() const { return config_; }
  /// Robot id the last tick chose as ball handler (-1 when none).
  int ball_handler_id() const { return ball_handler_id_; }

 private:
  struct Tick;  ///< one frame's geometry, roles and formation targets, shared by its behaviours (team_ai.cpp)

  void assign_roles(Tick& f);
  void redraw_runs(float t_s);
  void plan_formation(Tick& f) const;
  void keep_goal(const Tick& f, bool allow_intercept);
  void handle_ball(const Tick& f, bool can_dribble, bool shoot_only);
  void plan_ball_handler(const Tick& f, bool dribble_ok, bool shoot_only, bool is_keeper);
  void execute_ball_plan(const Tick& f, bool is_keeper);
  void formation_move(const Tick& f, int i, float max_speed, float ball_radius, bool stay_own_half);
  void hold_off(const Tick& f);
  void take_set_piece(const Tick& f);
  void defend_penalty(const Tick& f);
  void place_ball(const Tick& f);
  void clear_placement(const Tick& f);
  void play(const Tick& f);

  TeamAiConfig config_;
  Xorshift32 rng_;
  TeamCommands commands_;
  int ball_handler_id_ = -1;
  int pass_receiver_id_ = -1;  ///< receiver of the last pass while the ball travels to it
  float pass_until_t_s_ = 0.0f;
  float decision_t_s_ = -1.0f;  ///< when the ball handler last decided
  Action handler_plan_ = Action::kNone;
  int handler_plan_target_ = -1;
  Vec2f handler_plan_point_ = Vec2f::Zero();
  std::array<float, kMaxTeamRobots> run_offset_y_m_{};  ///< per attacker lane offset, redrawn now and then
  std::array<float, kMaxTeamRobots> run_offset_u_m_{};  ///< per attacker depth beyond the opponents' line
  float runs_redrawn_t_s_ = -1.0f;
  float pass_kick_t_s_ = 0.0f;
  float plan_kick_speed_mps_ = 0.0f;
  bool plan_chip_ = false;
  int dribble_robot_id_ = -1;
  Vec2f dribble_start_m_ = Vec2f::Zero();
  bool dribble_exhausted_ = false;
  float support_side_ = 1.0f;
};

}  // namespace kickscope::firmware
