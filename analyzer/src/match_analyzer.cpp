// The streaming stage of the match analysis: tracking, then kick, touch, ball-out and third detectors over a
// one-second window of estimates, referee bookkeeping, and running-play sampling; finish() hands the raw events
// to analyze() (stages.h).
#include "kickscope/analyzer/match_analyzer.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <utility>

#include "kickscope/analyzer/stages.h"
#include "kickscope/analyzer/tracking.h"
#include "kickscope/core/units.h"

namespace kickscope::analysis {

namespace {

/// How far a frame may lie before the latest analysed one and still be analysed: out-of-order frames of different
/// cameras are a frame period or two apart (16-33 ms at 60 Hz).
constexpr double kMaxStepBackS = 0.25;

/// Vision noise of a robot's and the ball's positions (about 1 cm each) plus the dribbler's give: a ball this
/// much farther than robot radius plus ball radius from a robot's centre still sits at its front.
constexpr double kFrontSlackM = 0.04;
/// How long a ball must have sat at a robot's front before a kick to count as kicked from its dribbler: two
/// nominal 60 Hz camera periods and more (a ball bouncing off the front touches it for one or two frames).
constexpr double kHeldS = 0.05;

/// How far `t_s` lies before `latest_s` when that is more than kMaxStepBackS (the clock went back: skip it);
/// otherwise nothing, and `latest_s` moves on to `t_s` if that is later.
std::optional<double> step_back(std::optional<double>& latest_s, double t_s) {
  if (latest_s && *latest_s - t_s > kMaxStepBackS) return *latest_s - t_s;
  latest_s = std::max(latest_s.value_or(t_s), t_s);
  return std::nullopt;
}

/// How far a frame may lie after the latest analysed one of its kind and be analysed at once. A frame further
/// ahead waits for the next frame of its kind (see AheadGuard).
constexpr double kMaxAheadS = 0.25;

/// Holds a frame that lies far after the latest one of its kind until the next frame of that kind says what it
/// was. When the next frame follows the held one (the clock jumped: a tracker restarted after a pause, a gap in
/// the log), both are analysed. When it does not (it follows the latest analysed frame instead), the held frame
/// had a bad timestamp and is dropped. Analysed at once, a single frame with a time far in the future would
/// move the clock forward, and every later frame would lie before it and be skipped as a step back.
template <class Frame>
struct AheadGuard {
  std::optional<double> latest_s;  ///< the latest time of a frame let through
  std::optional<Frame> held;
  double held_s = 0.0;
};

/// Longest time between a detection and the next one for the detection to be a kick onset: two missed
/// frames at 60 Hz (emit_kick takes the ball as hidden before an onset after such a gap, too).
constexpr double kMaxOnsetGapS = 0.05;
// How far back a robot that held the ball may have hidden a kick from the cameras (a few frames around a gap).
constexpr double kHiddenHeldS = 0.3;

/// Shortest time over which a single step between two detections measures the ball's velocity: half a frame
/// at 60 Hz. Cameras seeing the ball a few ms apart (3-5 % of the rows of real recordings, 4 ms apart in the
/// simulator's four-camera fields) differ by a centimetre of calibration, which over 2 ms reads as 5 m/s.
constexpr double kMinStepS = 0.008;

/// How many standard deviations of a single step's speed noise a kick seen in one step must gain beyond
/// kick_min_dv_mps (which is ten times the noise of a fit over a window, far less than a step's).
constexpr double kStepNoiseSigmas = 3.0;
// A chip fit (chip_along_heading) explains the detections when its residual RMS is within this many detection
// sigmas (a fit of the right model leaves about one), over at least this many detections (p0, the gain and the
// rise take three; the rest test the model).
constexpr double kChipFitSigmas = 2.0;
constexpr size_t kChipMinDetections = 5;
// A chip kicker's wedge lifts the ball at a fixed angle, 45 degrees in the simulator (robot_model's
// kick_velocity); no chip leaves steeper than 60 degrees (rise at most tan(60 deg) times the horizontal gain):
// a fit that needs a steeper rise explains a ball turned off the heading on the ground (by a second robot's
// hull), whose one-camera view a steep chip also fits.
constexpr double kChipMaxRiseOverGain = 1.7320508075688772;
constexpr double kGravityMps2 = 9.81;

/// One moment of the world: the ball estimate and the robots predicted to its time.
struct Sample {
  uint64_t seq = 0;
  BallEstimate ball;
  std::vector<RobotEstimate> robots;
};

/// Least-squares line through (t, p) of samples [first, last] about t0: returns (position at t0, velocity).
struct LineFit {
  Vec2 pos_m = Vec2::Zero();
  Vec2 vel_mps = Vec2::Zero();
  int n = 0;
};

LineFit fit_line(const std::deque<Sample>& s, size_t first, size_t last, double t0) {
  LineFit f;
  double st = 0, stt = 0;
  Vec2 sp = Vec2::Zero(), stp = Vec2::Zero();
  for (size_t i = first; i <= last; ++i) {
    const double t = s[i].ball.t_s - t0;
    st += t;
    stt += t * t;
    sp += s[i].ball.measured_m;
    stp += t * s[i].ball.measured_m;
    ++f.n;
  }
  const double n = f.n;
  const double den = n * stt - st * st;
  if (f.n < 2 || den <= 1e-12) {
    f.pos_m = sp / std::max(1.0, n);
    return f;
  }
  f.vel_mps = (n * stp - st * sp) / den;
  f.pos_m = (sp - f.vel_mps * st) / n;
  return f;
}

/// Whether the detections first..last (inclusive) show the one motion of `f` (their fit, positions relative to
/// `t0`): each lies on the line within three sigma of its residual, sigma = `noise_m` sqrt(1 - h) with h the
/// detection's leverage in the fit (a fit of few detections absorbs part of their noise; the middle one of three
/// equally spaced has sqrt(2/3)). Three that span a bounce (the last already rebounding) do not.
bool on_one_line(const std::deque<Sample>& s, size_t first, size_t last, const LineFit& f, double t0, double noise_m) {
  const double n = static_cast<double>(last - first + 1);
  double mean_t = 0.0;
  for (size_t i = first; i <= last; ++i) mean_t += (s[i].ball.t_s - t0) / n;
  double stt = 0.0;
  for (size_t i = first; i <= last; ++i) stt += (s[i].ball.t_s - t0 - mean_t) * (s[i].ball.t_s - t0 - mean_t);
  if (stt <= 1e-12) return true;
  for (size_t i = first; i <= last; ++i) {
    const double t = s[i].ball.t_s - t0;
    const double leverage = 1.0 / n + (t - mean_t) * (t - mean_t) / stt;
    const double residual_m = (s[i].ball.measured_m - (f.pos_m + f.vel_mps * t)).norm();
    if (residual_m > 3.0 * noise_m * std::sqrt(std::max(0.0, 1.0 - leverage))) return false;
  }
  return true;
}

const RobotEstimate* nearest_robot(const std::vector<RobotEstimate>& robots, const Vec2& p, double* dist) {
  const RobotEstimate* best = nullptr;
  double best_d = 1e18;
  for (const auto& r : robots) {
    const double d = (r.pos_m - p).norm();
    if (d < best_d) {
      best_d = d;
      best = &r;
    }
  }
  if (dist) *dist = best_d;
  return best;
}

const RobotEstimate* find_robot(const std::vector<RobotEstimate>& robots, TeamColor team, uint32_t id) {
  for (const auto& r : robots) {
    if (r.team == team && r.id == id) return &r;
  }
  return nullptr;
}

}  // namespace

struct MatchAnalyzer::Impl {
  explicit Impl(const AnalysisConfig& c) : config(c), field(c.field), balls(c.tracking), robots(c.tracking) {}

  AnalysisConfig config;
  FieldGeometry field;
  BallModel ball_model;
  BallTracker balls;
  RobotTracker robots;
  MatchResult result;
  RawEvents raw;

  // Which of tracker packets and raw detections drive the analysis, and the clock (gate.now_s(): the latest
  // vision or tracker time; referee messages take effect at it).
  TrackerGate gate{config.tracking};
  /// Robot lists of samples that left the window, reused for new samples (no allocation per tracker frame).
  std::vector<std::vector<RobotEstimate>> spare_robots;

  // Window of recent samples.
  std::deque<Sample> window;
  uint64_t next_seq = 0;
  uint64_t next_eval_seq = 0;  ///< next kick-onset candidate to evaluate

  // Kick candidate being grown (the onset with the largest velocity change).
  struct KickCandidate {
    uint64_t seq;
    double score;
    double t_s;
    Vec2 dir;  ///< of the ball after the onset
  };
  std::optional<KickCandidate> kick_candidate;
  /// Every candidate onset since kick_candidate began (one run of onsets, in time order).
  std::vector<KickCandidate> run;
  double last_kick_s = -1e18;
  double last_candidate_s = -1e18;

  // Contact in progress and contacts waiting for their after-window.
  struct Contact {
    TeamColor team;
    uint32_t id;
    double t_start_s;
    double t_last_s;
    Vec2 pos_m;
    double slow_s = 0.0;
    double last_t_s;
    bool controlled = false;
    Vec2 v_before = Vec2::Zero();
  };
  std::optional<Contact> contact;
  std::vector<Contact> pending_contacts;

  // Ball inside the field / inside a third.
  bool ball_inside = false;
  std::optional<Vec2> last_ball_pos;
  int third_side = 0;
  double third_enter_s = 0.0;

  // Referee state.
  std::optional<uint32_t> command_counter;
  Command command = Command::kHalt;
  bool running = false;
  std::optional<uint32_t> yellow_score, blue_score;
  std::optional<bool> blue_on_positive;
  uint32_t yellow_keeper = 0, blue_keeper = 0;
  bool have_keepers = false;
  std::set<std::string> seen_event_keys;

  // Inferred sides: running sum of (mean x of blue) - (mean x of yellow).
  double side_evidence = 0.0;

  std::function<void(const TrackedSample&)> tracked_sink;
  std::function<void(const OffsideSample&)> offside_sink;
  double next_offside_s = -1e18;
  double next_tracked_s = -1e18;

  void on_sample(Sample sample);

  // The window, the contacts, the trackers and the sampling clocks assume that time does not go back by more
  // than out-of-order camera frames do. A frame further back than the latest analysed one of its source (a
  // tracker whose clock was reset, two logs joined into one) is skipped and counted, as is every frame after
  // it until the clock has caught up; analysed, it would stop the window from trimming (memory would grow with
  // the rest of the log) and restart every robot track. Tracker frames and detections are compared with their
  // own kind: a tracker on another machine may run a little ahead of the cameras. The tracker frames' clock is
  // that of their AheadGuard (the latest time let through is the latest time analysed); detections have one of
  // their own, since the raw path checks them only while the tracker does not drive.
  std::optional<double> latest_detection_s;
  std::optional<double> latest_referee_s;  ///< packet time of the latest referee message analysed
  AheadGuard<TrackedFrame> tracked_ahead;
  AheadGuard<DetectionFrame> detection_ahead;
  std::optional<double> referee_ahead_s;  ///< a referee packet time far ahead, waiting for the next to follow it
  void count_far_ahead(double latest_s, double ahead_s) {
    if (result.stats.frames_far_ahead++ == 0) result.stats.first_far_ahead_t_s = latest_s;
    result.stats.largest_far_ahead_s = std::max(result.stats.largest_far_ahead_s, ahead_s);
  }
  /// Passes `frame` (at `t_s`) through `guard`: calls `analyse` for a held frame that `frame` confirms, and
  /// returns whether `frame` is to be analysed now (false: it is held).
  template <class Frame, class Analyse>
  bool let_through(AheadGuard<Frame>& guard, const Frame& frame, double t_s, Analyse&& analyse) {
    if (guard.held) {
      if (t_s >= guard.held_s - kMaxStepBackS && t_s - guard.held_s <= kMaxAheadS) {
        Frame held = std::move(*guard.held);
        guard.held.reset();
        guard.latest_s = guard.held_s;
        analyse(held);
      } else {
        count_far_ahead(*guard.latest_s, guard.held_s - *guard.latest_s);
        guard.held.reset();
      }
    }
    if (guard.latest_s && t_s - *guard.latest_s > kMaxAheadS) {
      guard.held = frame;
      guard.held_s = t_s;
      return false;
    }
    guard.latest_s = std::max(guard.latest_s.value_or(t_s), t_s);
    return true;
  }
  /// A held frame that no later frame confirmed (the log ended): dropped.
  template <class Frame>
  void drop_held(AheadGuard<Frame>& guard) {
    if (guard.held) count_far_ahead(*guard.latest_s, guard.held_s - *guard.latest_s);
    guard.held.reset();
  }
  void analyse_tracked(const TrackedFrame& frame);
  void analyse_detection(const DetectionFrame& frame);
  bool skip_step_back(double t_s, std::optional<double>& latest_s) {
    const auto back_s = step_back(latest_s, t_s);
    if (!back_s) return false;
    if (result.stats.frames_back_in_time++ == 0) result.stats.first_step_back_t_s = *latest_s;
    result.stats.largest_step_back_s = std::max(result.stats.largest_step_back_s, *back_s);
    return true;
  }
  void evaluate_kicks(bool flush);
  /// Emits the kick of the run of candidate onsets ending now: its best candidate, or, when that is no kick (a
  /// reception, the ball then carried by the receiver until it kicks), the best onset more than a fit window
  /// after it, and so on. Resets the run; false when no kick was emitted.
  bool emit_run();
  /// Whether the ball of `s` lies within kick_robot_distance_m of a robot, the nearest such one not the robot of
  /// the last kick emitted (false without such a kick).
  bool at_other_robot_than_last_kicker(const Sample& s) const {
    if (raw.kicks.empty() || !raw.kicks.back().robot_id) return false;
    double d = 0.0;
    const RobotEstimate* r = nearest_robot(s.robots, s.ball.measured_m, &d);
    return r && d <= config.events.kick_robot_distance_m &&
           !(r->team == raw.kicks.back().team && r->id == *raw.kicks.back().robot_id);
  }
  /// Emits the kick of a candidate onset, in four steps below; false when the candidate is no kick (a bounce, a
  /// push, no kicker, faster than a ball can be kicked). A kick repeating the last one is not emitted again but
  /// returns true (it holds off the next onsets as a kick does).
  bool emit_kick(const KickCandidate& cand);
  /// Where the kick starts, and the fit after it.
  struct Onset {
    size_t index;   ///< into the window
    LineFit after;  ///< over span_s from the onset
    double span_s;
  };
  /// A ball received and kicked again within one fit window, or a kick blocked within one: the after-fit of the
  /// candidate onset `idx` mixes two motions. The kick starts where the after-fit is clearly fastest (by 10 %)
  /// within half a window after the candidate onset, over a full or a half window (at least three detections).
  Onset refine_onset(size_t idx) const;
  /// The initial speed of a kick from the after-fit over `span_s`: the window-average speed lags it by the
  /// sliding deceleration over half the span.
  double kick_speed(const LineFit& f, double span_s) const {
    return f.vel_mps.norm() + std::abs(ball_model.acc_slide_mps2) * 0.5 * span_s;
  }
  /// One step between two detections (at most 45 ms apart) at least shot_min_arrival_mps fast, then a turn of
  /// over 0.5 rad or a stop, from the detection before the candidate onset `idx` to half a window after it.
  struct BlockedStep {
    Vec2 vel_mps;  ///< of the step (a lower bound: the ball may have met the robot before its second detection)
    size_t index;  ///< of the step's first detection
  };
  /// A kick blocked within two camera frames (the ball meets a robot just in front of the kicker): the after-fit
  /// mixes the kick and the rebound, but the raw detections still show the kick as one fast step (BlockedStep)
  /// at least 1.2 times the after-fit's kick speed. Nothing when there is none.
  std::optional<BlockedStep> find_blocked_step(size_t idx, const Onset& o) const;
  /// A kick into a robot standing one or two camera frames in front of the kicker (stopped or deflected there):
  /// the ball sits at the front of oriented robot A (robot radius plus ball radius plus kFrontSlackM from its
  /// centre, bearing within kick_max_heading_error_rad of its heading) and the next detection of the same camera
  /// at least kMinStepS later and at most 45 ms later that lies within touch_distance_m of another robot B (one
  /// that was not at the ball before) shows one step away from A: at least kick_min_speed_mps fast, gaining
  /// kick_min_dv_mps plus kStepNoiseSigmas times the step's own speed noise along A's heading in A's frame,
  /// within kick_max_heading_error_rad of it, and faster in A's frame than a rebound of the ball's motion before
  /// (kick_max_restitution). What the ball does at B (stops, turns, is received) is B's: the fits after the onset
  /// mix it with the kick and say nothing about the kicker. The kick is A's.
  struct KickIntoRobot {
    RobotEstimate kicker;  ///< A, at the step's first detection
    size_t from, to;       ///< the step's detections (into the window): at A's front, at B
    Vec2 vel_mps;          ///< of the step: a lower bound of the kick's speed (the ball met B before `to`)
  };
  std::optional<KickIntoRobot> kick_into_robot(size_t from) const;
  /// The kick into a robot whose step starts within half a fit window of the candidate onset `idx` (the onset of
  /// a run may lie at the rebound after it), the fastest such step (a step from a detection before the kick
  /// spans more time than the kick's own); nothing when there is none.
  std::optional<KickIntoRobot> find_kick_into_robot(size_t idx) const;
  /// The kicker of the kick `k` (time, place, direction and speed from onset `o` of candidate `idx`): the
  /// nearest robot within kick_robot_distance_m (of the ball, or of where it touched the kicker's front when it
  /// was hidden, or of the ball at the candidate onset when the refined onset lies beyond reach) that adds speed
  /// (restitution check) and, when oriented, kicks along its heading; a farther one also needs the ball at its
  /// front. Sets k's team and robot, and its time and place where the kicker moves them (`blocked`: the step is
  /// the kick). False when no robot kicked.
  bool choose_kicker(size_t idx, const Onset& o, const std::optional<BlockedStep>& blocked, Kick& k) const;
  /// Whether robot `b` held the ball at its front over the last kHeldS before window[onset] (at least three
  /// detections, the robot as tracked at each): every detection at a bearing within kick_max_heading_error_rad
  /// of its heading, and their mean distance from its centre no more than robot radius plus ball radius (the
  /// ball touching its hull) plus three sigma of that mean's vision noise (ball and robot detections). A robot
  /// whose hull stays farther than that from the ball did not touch it, so did not hold it.
  bool touched_at_front(const RobotEstimate& b, size_t onset) const;
  /// Whether the ball leaving robot `r` at `vel_out` may have been squeezed out between r and a second robot
  /// touching it at `pos` (within touch_distance_m at window[onset]): two hulls closing on the ball give it at most
  /// (1 + kick_max_restitution) times their closing speed in r's frame (each bounce off one hull returns at most
  /// that share of the speed into it); a kick leaves faster than that by kick_min_dv_mps.
  bool squeezed(const RobotEstimate& r, const Vec2& pos, const Vec2& vel_out, size_t onset) const;
  /// A kick by robot `r` (heading `heading`, the ball held at its front) into a second robot touching the ball at
  /// `pos` at the onset, which turned it at once: a hull reverses only the ball's motion along its normal n (from
  /// its centre to the ball) and keeps the rest, so the ball leaving (`vel_out`, direction `dir`) is turned from
  /// the kicker's heading towards n, away from that robot. It is r's kick when it leaves faster in r's frame than
  /// two robots squeezing the ball can give it ((1 + kick_max_restitution) times their relative speed, which bounds
  /// their closing speed, plus kick_min_dv_mps), no other robot held the ball at its front (touched_at_front: either
  /// may have kicked), and the robot it met is not one whose own kick along its heading explains the motion (the ball
  /// at its front, leaving within kick_max_heading_error_rad of its heading). The caller applies the front cone
  /// (kick_front_max_heading_error_rad).
  bool kick_glanced_off(const RobotEstimate& r, const Vec2& heading, const Vec2& pos, const Vec2& vel_out,
                        const Vec2& dir, size_t onset) const;
  /// A chip along a kicker's heading, as the cameras see it: SSL-Vision reports no height, so a ball at height z
  /// under camera C at height H is seen at C + (b - C) H / (H - z), away from the camera (two cameras see it at
  /// two places). A chip leaving at horizontal velocity robot_vel + a heading and vertical speed vz (in the air:
  /// no friction, z = vz t - g t^2 / 2) from p0 is fitted to the detections of one fit window after the
  /// onset `o`, each taken back along its camera's ray to the height the chip has then, over vz (0.05 m/s steps
  /// up to ball_max_speed_mps) and the launch time (in quarters from the detection before the onset to the
  /// onset: the ball left unseen in between); p0 and a are least squares. A chip when the best fit leaves a residual
  /// RMS within kChipFitSigmas detection sigmas, gains kick_min_dv_mps along the heading and rises faster than
  /// kick_min_dv_mps (a flat kick off the heading is no chip). Only with the camera centres of the geometry
  /// packet's calibrations (every detection's camera known), at least kChipMinDetections detections, and a rise
  /// no steeper than a chip kicker's (kChipMaxRiseOverGain times the gain along the heading): a ball deflected
  /// off the heading on the ground by a second robot fits only a steeper chip in one camera's view, while a chip
  /// kicked past a robot next to the ball (a chipped clear under pressure) is seen beside it, as it flies over.
  struct ChipFit {
    Vec2 vel_mps;  ///< horizontal, field frame
    double vz_mps;
    double launch_s;
  };
  std::optional<ChipFit> chip_along_heading(const Onset& o, const RobotEstimate& kicker, const Vec2& heading) const;
  /// Camera centres (field frame, z the height) from the geometry packets' calibrations, by camera id.
  std::map<uint32_t, Vec3> camera_centres;
  /// Candidates split from one motion (a kick blocked at once turns the ball twice) can refine to the onset of
  /// the kick already emitted, or to one a frame later: by the same robot within kick_refractory_s it is that
  /// kick, counted once (no kicker recharges that fast; a blocker or a one-touch kicker is another robot).
  bool repeats_last_kick(const Kick& k) const;
  /// Whether the ball met the field's boundary wall within the fits that judge a kick: from one fit window before
  /// the candidate onset `idx` to one after the refined onset `onset` (a detection's centre within ball radius plus
  /// kFrontSlackM of the wall). The motion then changed at the wall (a bounce, or a ball pushed into it by a robot
  /// and squeezed out sideways between the robot and the wall), which the fits mix with what a robot did: no kick
  /// is judged on them. A ball at the wall is out of play (a placing robot pulls it off with its dribbler).
  bool met_wall(size_t idx, size_t onset) const;
  /// Whether the ball of onset `o` jumped instead of moving: a step between two detections within its after-fit
  /// at least kick_min_speed_mps fast, after which the ball rests at once (the fit over one fit window from the step's
  /// end, at least three detections, no faster than its noise) with no robot within touch_distance_m of where it rests,
  /// inside the field's walls and goal lines. A rolling ball slows by friction over seconds and stops within one frame
  /// only where it meets something (a robot, the wall, the goal frame); one that does not was moved with no path
  /// in between (put there by hand after a failed placement, or a ghost seen once). No kick is judged on it.
  bool jumped(const Onset& o) const;
  /// A least-squares line through the tracked positions of robot `r` (team and id) at the window's samples from
  /// `first` on while within `end_s` of time `t0_s`: its velocity, the samples with the robot and their distinct
  /// times (robot_velocity and robot_vel_over ask for three of one or the other).
  struct RobotLine {
    Vec2 vel_mps = Vec2::Zero();
    int samples = 0, times = 0;
    bool fitted = false;  ///< false where the times do not spread (the velocity is then meaningless)
  };
  RobotLine robot_line(const RobotEstimate& r, size_t first, double t0_s, double end_s) const;
  /// The velocity of robot `r` over the after-fit of onset `o`: a least-squares line through its positions in the
  /// window's samples over that span (at least three), else its estimate at the onset. A ball pushed by the body
  /// moves with the robot over that span; one robot velocity estimate (a difference of a few detections) can be
  /// off by a large share of a placing robot's 1 m/s.
  Vec2 robot_vel_over(const RobotEstimate& r, const Onset& o) const;
  void update_contact(const Sample& s, bool flush);
  void finalize_contacts(double t_now, bool flush);
  void update_ball_regions(const Sample& s);
  void sample_running_play(const Sample& s);
  int current_attack_dir(TeamColor team) const;
  /// The velocity of robot `r` (as tracked at window[idx]) at that detection: the least-squares line through its
  /// tracked positions (predicted to each detection's time) within fit_window_s either side (at least three
  /// distinct times; else its tracked velocity). The ball's touch does not change a robot's velocity (its mass is
  /// some 50 times the ball's), while its filtered velocity lags its acceleration and moves by up to 0.5 m/s from
  /// frame to frame (seed 24 at 8.87 s: 1.5 m/s tracked, 1.9 m/s driven); a push by another robot or a stop does,
  /// which bends the fit.
  Vec2 robot_velocity(size_t idx, const RobotEstimate& r) const;
  LineFit fit_before(size_t idx) const;
  LineFit fit_after(size_t idx) const { return fit_after(idx, config.events.fit_window_s); }
  LineFit fit_after(size_t idx, double span_s) const;
  /// The after-fit over one fit window up to the first gap in the detections (longer than kMaxOnsetGapS): a fit
  /// across the gap mixes the motion before it with a change the cameras did not see (a kick while the ball was
  /// hidden), which the first detection after the gap stands for.
  LineFit fit_after_to_gap(size_t idx) const;
  std::optional<size_t> index_of(uint64_t seq) const {
    if (window.empty() || seq < window.front().seq || seq > window.back().seq) return std::nullopt;
    return static_cast<size_t>(seq - window.front().seq);
  }
};

int MatchAnalyzer::Impl::current_attack_dir(TeamColor team) const {
  const bool blue_pos = blue_on_positive.value_or(side_evidence > 0.0);
  // The team defending +x attacks -x.
  const bool team_defends_pos = team == TeamColor::kBlue ? blue_pos : !blue_pos;
  return team_defends_pos ? -1 : 1;
}

MatchAnalyzer::Impl::RobotLine MatchAnalyzer::Impl::robot_line(const RobotEstimate& r, size_t first, double t0_s,
                                                               double end_s) const {
  double n = 0.0, st = 0.0, stt = 0.0;
  Vec2 sp = Vec2::Zero(), stp = Vec2::Zero();
  double last_t = -1e18;
  RobotLine line;
  for (size_t i = first; i < window.size() && window[i].ball.t_s - t0_s <= end_s; ++i) {
    const RobotEstimate* q = find_robot(window[i].robots, r.team, r.id);
    if (!q) continue;
    const double t = window[i].ball.t_s - t0_s;  // the sample's robots are predicted to its time
    if (t != last_t) ++line.times, last_t = t;
    ++line.samples;
    n += 1.0;
    st += t;
    stt += t * t;
    sp += q->pos_m;
    stp += t * q->pos_m;
  }
  const double den = n * stt - st * st;
  line.fitted = den > 1e-12;
  if (line.fitted) line.vel_mps = (n * stp - st * sp) / den;
  return line;
}

Vec2 MatchAnalyzer::Impl::robot_velocity(size_t idx, const RobotEstimate& r) const {
  const double t0 = window[idx].ball.t_s;
  const double span_s = config.events.fit_window_s;
  size_t first = idx;
  while (first > 0 && t0 - window[first - 1].ball.t_s <= span_s) --first;
  const RobotLine line = robot_line(r, first, t0, span_s);
  return line.times >= 3 && line.fitted ? line.vel_mps : r.vel_mps;
}

LineFit MatchAnalyzer::Impl::fit_before(size_t idx) const {
  // Samples within fit_window before the onset (the onset included), at least two, no older than 0.3 s.
  const double t0 = window[idx].ball.t_s;
  size_t first = idx;
  while (first > 0 && t0 - window[first - 1].ball.t_s <= config.events.fit_window_s) --first;
  if (first == idx && idx > 0 && t0 - window[idx - 1].ball.t_s <= 0.3) first = idx - 1;
  LineFit f = fit_line(window, first, idx, t0);
  if (first == idx) f.vel_mps.setZero();  // the ball was hidden before: held or at rest
  return f;
}

LineFit MatchAnalyzer::Impl::fit_after(size_t idx, double span_s) const {
  const double t0 = window[idx].ball.t_s;
  size_t last = idx;
  while (last + 1 < window.size() && window[last + 1].ball.t_s - t0 <= span_s) ++last;
  return fit_line(window, idx, last, t0);
}

LineFit MatchAnalyzer::Impl::fit_after_to_gap(size_t idx) const {
  const double t0 = window[idx].ball.t_s;
  size_t last = idx;
  while (last + 1 < window.size() && window[last + 1].ball.t_s - t0 <= config.events.fit_window_s &&
         window[last + 1].ball.t_s - window[last].ball.t_s <= kMaxOnsetGapS) {
    ++last;
  }
  return fit_line(window, idx, last, t0);
}

void MatchAnalyzer::Impl::on_sample(Sample sample) {
  sample.seq = next_seq++;
  ++result.stats.ball_estimates;
  // Side evidence from the robots (used only when the referee never says).
  double yx = 0, bx = 0;
  int yn = 0, bn = 0;
  for (const auto& r : sample.robots) {
    if (r.team == TeamColor::kYellow) yx += r.pos_m.x(), ++yn;
    if (r.team == TeamColor::kBlue) bx += r.pos_m.x(), ++bn;
  }
  if (yn > 0 && bn > 0) side_evidence += bx / bn - yx / yn;

  window.push_back(std::move(sample));
  const Sample& s = window.back();
  // A command sent before the ball was ever seen takes the first ball position after it.
  if (!raw.commands.empty() && !raw.commands.back().ball_pos_m) raw.commands.back().ball_pos_m = s.ball.pos_m;
  update_ball_regions(s);
  update_contact(s, false);
  evaluate_kicks(false);
  finalize_contacts(s.ball.t_s, false);
  sample_running_play(s);
  // Keep one second (and always the samples still to be evaluated).
  while (window.size() > 2 && s.ball.t_s - window.front().ball.t_s > 1.0 && window.front().seq + 1 < next_eval_seq) {
    if (spare_robots.size() < 8) spare_robots.push_back(std::move(window.front().robots));
    window.pop_front();
  }
}

void MatchAnalyzer::Impl::evaluate_kicks(bool flush) {
  const EventConfig& ec = config.events;
  while (auto idx = index_of(next_eval_seq)) {
    const double t0 = window[*idx].ball.t_s;
    if (!flush && window.back().ball.t_s - t0 < ec.fit_window_s) break;
    // After a gap the onset's own detection belongs to the motion after it: the motion before is that of the
    // detections before the gap (a fit spanning the gap would see the change as motion before it).
    const bool gap_before = *idx > 0 && t0 - window[*idx - 1].ball.t_s > kMaxOnsetGapS;
    const LineFit before = gap_before ? fit_before(*idx - 1) : fit_before(*idx);
    const LineFit after = fit_after(*idx);
    // The velocity gained along the new direction: a kick or a deflection, never a ball being stopped.
    const double after_speed = after.vel_mps.norm();
    double score = after_speed > 1e-9 ? (after.vel_mps - before.vel_mps).dot(after.vel_mps / after_speed) : 0.0;
    // The detections up to a gap inside the after-fit show no gain: the change came while the ball was not
    // seen, and the first detection after the gap stands for it (the fit across the gap mixes both motions)
    // where that detection can be an onset (no second gap right after it: a sparse camera's detections are
    // each followed by one). The detections before the gap span one camera's step (kMinStepS): views of two
    // cameras a few ms apart differ by their calibrations, not by the ball's motion.
    const LineFit to_gap = fit_after_to_gap(*idx);
    const size_t gap_at = *idx + static_cast<size_t>(to_gap.n) - 1;
    const bool change_in_gap = to_gap.n >= 2 && to_gap.n < after.n && gap_at + 2 < window.size() &&
                               window[gap_at + 2].ball.t_s - window[gap_at + 1].ball.t_s <= kMaxOnsetGapS &&
                               window[gap_at].ball.t_s - t0 >= kMinStepS &&
                               window[gap_at].ball.camera_id == window[*idx].ball.camera_id &&
                               (to_gap.vel_mps - before.vel_mps).norm() < ec.kick_min_dv_mps;
    // Onsets within the refractory time of the last candidate are the same kick seen by straddling windows,
    // unless the ball is then at another robot than the last kicker: a one-touch kick (or a block) right after
    // a kick is that robot's kick. The hold-off is per robot: a kicker recharges, the next robot need not.
    const bool held_off = !kick_candidate && t0 - last_candidate_s < ec.kick_refractory_s &&
                          !at_other_robot_than_last_kicker(window[*idx]);
    // A detection followed by a gap (the ball hidden, or not seen) is no onset: the motion changed somewhere in
    // the gap, and the first detection after it stands for the change (emit_kick moves it back to the kicker).
    const bool gap_after = *idx + 1 < window.size() && window[*idx + 1].ball.t_s - t0 > kMaxOnsetGapS;
    const bool fits_kick = !gap_after && !change_in_gap && after.n >= 3 && score >= ec.kick_min_dv_mps &&
                           after.vel_mps.norm() >= ec.kick_min_speed_mps;
    // A kick into a robot one or two frames away: one step from the kicker's front to that robot, which the
    // fits after it mix with what the robot did (a ball stopped there shows no motion after it at all).
    const std::optional<KickIntoRobot> into = fits_kick || held_off ? std::nullopt : kick_into_robot(*idx);
    const bool is_candidate = (fits_kick || into) && !held_off;
    Vec2 dir = after_speed > 1e-9 ? Vec2(after.vel_mps / after_speed) : Vec2::UnitX();
    if (into) {
      dir = into->vel_mps.normalized();
      score = (into->vel_mps - before.vel_mps).dot(dir);
    }
    // A second change of direction while a candidate grows (a shot blocked right after the kick) is a second
    // event: the first is emitted, not swallowed by the larger one.
    const bool new_event = kick_candidate && is_candidate && dir.dot(kick_candidate->dir) < std::cos(0.5);
    if (kick_candidate && (!is_candidate || new_event)) {
      // A rejected candidate (a rebound) does not hold off the kick that may follow it at once.
      if (!emit_run()) last_candidate_s = -1e18;
    }
    if (is_candidate && (!kick_candidate || score > kick_candidate->score)) {
      kick_candidate = KickCandidate{window[*idx].seq, score, t0, dir};
    }
    if (is_candidate) run.push_back(KickCandidate{window[*idx].seq, score, t0, dir});
    if (is_candidate) last_candidate_s = t0;
    ++next_eval_seq;
  }
  if (flush && kick_candidate) emit_run();
}

bool MatchAnalyzer::Impl::emit_run() {
  bool emitted = emit_kick(*kick_candidate);
  for (double tried_s = kick_candidate->t_s; !emitted;) {
    const KickCandidate* next = nullptr;
    for (const KickCandidate& c : run) {
      if (c.t_s > tried_s + config.events.fit_window_s && (!next || c.score > next->score)) next = &c;
    }
    if (!next) break;
    tried_s = next->t_s;
    emitted = emit_kick(*next);
  }
  kick_candidate.reset();
  run.clear();
  return emitted;
}

MatchAnalyzer::Impl::Onset MatchAnalyzer::Impl::refine_onset(size_t idx) const {
  const EventConfig& ec = config.events;
  Onset o{idx, fit_after(idx), ec.fit_window_s};
  for (size_t j = idx; j < window.size() && window[j].ball.t_s - window[idx].ball.t_s <= 0.5 * ec.fit_window_s; ++j) {
    for (const double span_s : {ec.fit_window_s, 0.5 * ec.fit_window_s}) {
      const LineFit f = fit_after(j, span_s);
      if (f.n >= 3 && kick_speed(f, span_s) > 1.1 * kick_speed(o.after, o.span_s)) o = Onset{j, f, span_s};
    }
  }
  return o;
}

std::optional<MatchAnalyzer::Impl::BlockedStep> MatchAnalyzer::Impl::find_blocked_step(size_t idx,
                                                                                       const Onset& o) const {
  const EventConfig& ec = config.events;
  // From the detection before the candidate onset to half a window after it (the refined onset may lie after
  // the fast step).
  const size_t first = idx > 0 ? idx - 1 : 0;
  // A step ends at the next detection of the same camera at least kMinStepS later (at most 45 ms: one or two
  // frames): two cameras a few ms apart disagree by their calibrations, not by the ball's motion.
  const auto step_end = [&](size_t j) -> std::optional<size_t> {
    for (size_t e = j + 1; e < window.size() && window[e].ball.t_s - window[j].ball.t_s <= 0.045; ++e) {
      if (window[e].ball.camera_id == window[j].ball.camera_id &&
          window[e].ball.t_s - window[j].ball.t_s >= kMinStepS) {
        return e;
      }
    }
    return std::nullopt;
  };
  const auto step_vel = [&](size_t j, size_t e) {
    return Vec2((window[e].ball.measured_m - window[j].ball.measured_m) / (window[e].ball.t_s - window[j].ball.t_s));
  };
  size_t best_j = first, best_e = first;
  double best_v = 0.0;
  for (size_t j = first; j + 1 < window.size() && window[j].ball.t_s - window[idx].ball.t_s <= 0.5 * ec.fit_window_s;
       ++j) {
    const auto e = step_end(j);
    if (!e) continue;
    const double v = step_vel(j, *e).norm();
    if (v > best_v) best_v = v, best_j = j, best_e = *e;
  }
  const auto next_e = best_v >= ec.shot_min_arrival_mps ? step_end(best_e) : std::nullopt;
  if (!next_e) return std::nullopt;
  const Vec2 v1 = step_vel(best_j, best_e);
  const Vec2 v2 = step_vel(best_e, *next_e);
  const bool turned = v2.norm() < 0.5 * v1.norm() || v2.dot(v1) < std::cos(0.5) * v2.norm() * v1.norm();
  if (turned && v1.norm() >= 1.2 * kick_speed(o.after, o.span_s)) return BlockedStep{v1, best_j};
  return std::nullopt;
}

std::optional<MatchAnalyzer::Impl::KickIntoRobot> MatchAnalyzer::Impl::kick_into_robot(size_t from) const {
  const EventConfig& ec = config.events;
  const Sample& a = window[from];
  const double front_m = field.max_robot_radius_m + field.ball_radius_m + kFrontSlackM;
  const RobotEstimate* kicker = nullptr;
  double best_d = front_m;
  for (const auto& r : a.robots) {
    const Vec2 rel = a.ball.measured_m - r.pos_m;
    const double d = rel.norm();
    if (!r.oriented || d > best_d || d < 1e-6) continue;
    const Vec2 heading(std::cos(r.orientation_rad), std::sin(r.orientation_rad));
    if (heading.dot(rel / d) < std::cos(ec.kick_max_heading_error_rad)) continue;
    best_d = d;
    kicker = &r;
  }
  if (!kicker) return std::nullopt;
  const Vec2 heading(std::cos(kicker->orientation_rad), std::sin(kicker->orientation_rad));
  // The ball just before: the last three detections within a third of a fit window where they lie on their
  // line (one motion; three spanning a bounce off the kicker, the last already rebounding, do not), else the
  // before-fit.
  bool short_fit = from >= 2 && a.ball.t_s - window[from - 2].ball.t_s <= ec.fit_window_s / 3.0 + 1e-6;
  const LineFit short_before = short_fit ? fit_line(window, from - 2, from, a.ball.t_s) : LineFit{};
  short_fit =
      short_fit && on_one_line(window, from - 2, from, short_before, a.ball.t_s, config.tracking.ball_meas_noise_m);
  const LineFit before = short_fit ? short_before : fit_before(from);
  // The kicker's velocity at the step: tracked, and fitted through its positions (see choose_kicker's bounce
  // test); the step is a kick only in the frame of both.
  const Vec2 kicker_vels[2] = {kicker->vel_mps, robot_velocity(from, *kicker)};
  for (size_t e = from + 1; e < window.size() && window[e].ball.t_s - a.ball.t_s <= 0.045; ++e) {
    const Sample& b = window[e];
    const double dt = b.ball.t_s - a.ball.t_s;
    if (b.ball.camera_id != a.ball.camera_id || dt < kMinStepS) continue;
    const bool at_blocker = std::any_of(b.robots.begin(), b.robots.end(), [&](const RobotEstimate& r) {
      if ((r.team == kicker->team && r.id == kicker->id) ||
          (b.ball.measured_m - r.pos_m).norm() > ec.touch_distance_m) {
        return false;
      }
      const RobotEstimate* then = find_robot(a.robots, r.team, r.id);
      return !then || (a.ball.measured_m - then->pos_m).norm() > ec.touch_distance_m;  // not at the ball already
    });
    if (!at_blocker) continue;  // the ball in flight: the next detection of the camera
    const Vec2 v = (b.ball.measured_m - a.ball.measured_m) / dt;
    // One step is noisier than a fit: its speed error is sqrt(2) times the position noise over dt.
    const double step_noise_mps = std::sqrt(2.0) * config.tracking.ball_meas_noise_m / dt;
    bool kicked =
        v.norm() >= ec.kick_min_speed_mps && heading.dot(v.normalized()) >= std::cos(ec.kick_max_heading_error_rad);
    for (const Vec2& kv : kicker_vels) {
      const Vec2 w = v - kv;
      const double w_in = (before.vel_mps - kv).norm();
      kicked = kicked && w.dot(heading) >= ec.kick_min_dv_mps + kStepNoiseSigmas * step_noise_mps &&
               w.norm() >= ec.kick_max_restitution * w_in + 0.25 * ec.kick_min_dv_mps;
    }
    if (!kicked) return std::nullopt;
    return KickIntoRobot{*kicker, from, e, v};
  }
  return std::nullopt;
}

std::optional<MatchAnalyzer::Impl::KickIntoRobot> MatchAnalyzer::Impl::find_kick_into_robot(size_t idx) const {
  const double half_s = 0.5 * config.events.fit_window_s;
  size_t first = idx;
  while (first > 0 && window[idx].ball.t_s - window[first - 1].ball.t_s <= half_s) --first;
  std::optional<KickIntoRobot> best;
  for (size_t j = first; j < window.size() && window[j].ball.t_s - window[idx].ball.t_s <= half_s; ++j) {
    auto into = kick_into_robot(j);
    if (into && (!best || into->vel_mps.norm() > best->vel_mps.norm())) best = into;
  }
  return best;
}

bool MatchAnalyzer::Impl::choose_kicker(size_t idx, const Onset& o, const std::optional<BlockedStep>& blocked,
                                        Kick& k) const {
  const EventConfig& ec = config.events;
  const Sample& s = window[o.index];
  // As in evaluate_kicks: after a gap the motion before is that of the detections before the gap (a fit
  // spanning the gap sees the kick as the incoming ball, which the restitution test would then compare with).
  const bool gap_before = idx > 0 && window[idx].ball.t_s - window[idx - 1].ball.t_s > kMaxOnsetGapS;
  const LineFit before = gap_before ? fit_before(idx - 1) : fit_before(idx);
  // The ball just before the kick, from the last detections up to the onset (at most one third of a fit window,
  // three detections): a ball received and kicked again within one fit window moved with the receiver there,
  // which the full before-fit (still the incoming ball) does not show.
  std::optional<LineFit> before_short;
  if (o.index >= 2 && k.t_s - window[o.index - 2].ball.t_s <= ec.fit_window_s / 3.0 + 1e-6) {
    before_short = fit_line(window, o.index - 2, o.index, k.t_s);
    if (!on_one_line(window, o.index - 2, o.index, *before_short, k.t_s, config.tracking.ball_meas_noise_m)) {
      before_short.reset();
    }
  }
  // The step between the last two detections up to the onset, when one camera saw both within that third.
  std::optional<Vec2> rest_step;
  if (o.index >= 1 && window[o.index - 1].ball.camera_id == s.ball.camera_id &&
      k.t_s - window[o.index - 1].ball.t_s <= ec.fit_window_s / 3.0 + 1e-6 &&
      k.t_s - window[o.index - 1].ball.t_s >= kMinStepS) {
    rest_step =
        Vec2((s.ball.measured_m - window[o.index - 1].ball.measured_m) / (k.t_s - window[o.index - 1].ball.t_s));
  }
  // The kicker is the robot at the ball whose kick explains the motion; a second robot next to the ball (an
  // opponent contesting it, a teammate) may be nearer. Candidates in order of distance.
  // The ball may have been hidden by the kicker: the onset then moves back along the path to where the ball
  // touched the robot's front (robot radius plus ball radius from its centre, at most 1 m back). The hider is
  // the robot nearest the ball, or one that held the ball within kHiddenHeldS before the onset (within
  // kick_robot_distance_m, moving with it within control_max_speed_mps): a kick seen only after the frames it
  // was hidden in may reappear 0.2-0.5 m out, next to another robot (real vision). A ball seen only coming at
  // a robot was not held by it (a shot unseen on its way to the keeper rebounds from the keeper).
  const bool hidden_before = o.index == 0 || k.t_s - window[o.index - 1].ball.t_s > 0.05;
  const RobotEstimate* nearest = nearest_robot(s.robots, k.pos_m, nullptr);
  const auto may_have_hidden = [&](const RobotEstimate& r) {
    if (!hidden_before) return false;
    if (&r == nearest) return true;
    for (size_t i = o.index; i-- > 0 && k.t_s - window[i].ball.t_s <= kHiddenHeldS;) {
      const Vec2 robot_then = r.pos_m - r.vel_mps * (k.t_s - window[i].ball.t_s);  // back along its velocity
      if ((window[i].ball.measured_m - robot_then).norm() <= ec.kick_robot_distance_m &&
          (fit_before(i).vel_mps - r.vel_mps).norm() <= ec.control_max_speed_mps) {
        return true;
      }
    }
    return false;
  };
  const auto back_along_path = [&](const RobotEstimate& r) {
    const double along = (k.pos_m - r.pos_m).dot(k.dir) - field.max_robot_radius_m - field.ball_radius_m;
    return std::clamp(along, 0.0, 1.0);
  };
  std::vector<std::pair<double, const RobotEstimate*>> near;
  for (const auto& r : s.robots) {
    double d = (r.pos_m - k.pos_m).norm();
    if (may_have_hidden(r)) d = std::min(d, (k.pos_m - k.dir * back_along_path(r) - r.pos_m).norm());
    near.emplace_back(d, &r);
  }
  std::sort(near.begin(), near.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (size_t ri = 0; ri < near.size() && (ri == 0 || near[ri].first <= ec.kick_robot_distance_m); ++ri) {
    const RobotEstimate* r = near[ri].second;
    bool glanced = false;  // kicked into a second robot whose hull turned the ball at once (kick_glanced_off)
    double d = (r->pos_m - k.pos_m).norm();
    Vec2 pos = k.pos_m;
    double t_s = k.t_s;
    if (may_have_hidden(*r)) {
      const double s_back = back_along_path(*r);
      const Vec2 p = k.pos_m - k.dir * s_back;
      const double dp = (p - r->pos_m).norm();
      if (dp < d) {
        pos = p;
        t_s -= s_back / std::max(k.speed_mps, 0.1);
        d = dp;
      }
    }
    if (o.index > idx && d > ec.kick_robot_distance_m) {
      // The refined onset (where the after-fit is fastest) may lie a few frames into the kick, the ball
      // already out of the kicker's reach (up to 50 ms and 0.45 m on real vision, a fit of three detections
      // being noisy): the kick started no later than the candidate onset, where the velocity change began.
      const Vec2 p = window[idx].ball.measured_m;
      const double dp = (p - r->pos_m).norm();
      if (dp < d) {
        pos = p;
        t_s = window[idx].ball.t_s;
        d = dp;
      }
    }
    if (d > ec.kick_robot_distance_m) continue;  // a bounce off a wall or a post
    // In the robot's frame a bounce leaves the ball slower than it came (restitution below
    // kick_max_restitution); a kicker adds speed. This separates receptions that rebound off a moving robot
    // from kicks, one-touch kicks of a fast incoming ball included.
    // The ball's speed arriving in the frame of a robot moving at `rv`.
    const auto arriving_speed = [&](const Vec2& rv) {
      double w = (before.vel_mps - rv).norm();
      if (before_short) w = std::min(w, (before_short->vel_mps - rv).norm());
      // A ball received and kicked within two frames: too few detections after the reception for the short
      // fit, but one camera's step between the last two shows it at rest at the robot (no faster than a
      // controlled ball). Leaving faster than a controlled ball plus a kick's gain, it was kicked from rest: the
      // incoming ball, stopped in between, is not what the kicker's restitution acts on.
      if (!before_short && rest_step) {
        const double w_rest = (*rest_step - rv).norm();
        const double w_out_now = (o.after.vel_mps - rv).norm();
        if (w_rest <= ec.control_max_speed_mps && w_out_now > ec.control_max_speed_mps + ec.kick_min_dv_mps) {
          w = std::min(w, w_rest);
        }
      }
      return w;
    };
    const double w_in = arriving_speed(r->vel_mps);
    // Blocked at once: only when the fast step leaves along the heading of an oriented kicker.
    // The heading the kicker had when the ball left, which lies between the candidate onset (where the
    // velocity change began) and a refined onset up to 50 ms into the kick (a keeper turning at 250 deg/s
    // turns 12 degrees there): of the two, the one nearer the ball's direction, for a robot alone at the ball
    // (next to a second robot, a receiver turning to the ball would take a pass it did not kick).
    const bool alone_at_ball = ri == 0 && (near.size() < 2 || near[1].first > ec.kick_robot_distance_m);
    const RobotEstimate* at_start =
        o.index > idx && alone_at_ball ? find_robot(window[idx].robots, r->team, r->id) : nullptr;
    double heading_rad = r->orientation_rad;
    if (at_start && at_start->oriented &&
        std::cos(at_start->orientation_rad - std::atan2(k.dir.y(), k.dir.x())) >
            std::cos(heading_rad - std::atan2(k.dir.y(), k.dir.x()))) {
      heading_rad = at_start->orientation_rad;
    }
    const Vec2 heading(std::cos(heading_rad), std::sin(heading_rad));
    const bool use_blocked =
        blocked && r->oriented && blocked->vel_mps.norm() <= config.tracking.ball_max_speed_mps &&
        heading.dot(blocked->vel_mps.normalized()) >= std::cos(0.5 * ec.kick_max_heading_error_rad);
    Vec2 vel_out = use_blocked ? blocked->vel_mps : o.after.vel_mps;
    Vec2 dir = use_blocked ? heading : k.dir;
    const double w_out = (vel_out - r->vel_mps).norm();
    // The ball arriving at the robot nearest it and touching it: a motion that this robot's bounce explains (no
    // gain over restitution, or leaving off its heading, in its frame or not) is a deflection by it, not a kick by a
    // robot farther away (whose front the deflected ball may cross).
    const bool deflected_by_nearest = ri == 0 && d <= ec.touch_distance_m && w_in > ec.control_max_speed_mps;
    // A bounce off the robot keeps at most kick_max_restitution of the ball's speed in its frame, a kicker adds
    // speed. The robot's velocity at the contact lies between its tracked velocity (which lags its acceleration
    // and is noisy) and the fit through its positions (robot_velocity; which a push by another robot bends): a
    // motion that either explains as a bounce is one.
    const auto bounce_in_frame = [&](const Vec2& rv) {
      return (vel_out - rv).norm() < ec.kick_max_restitution * arriving_speed(rv) + 0.25 * ec.kick_min_dv_mps;
    };
    if (bounce_in_frame(r->vel_mps) || bounce_in_frame(robot_velocity(o.index, *r))) {
      if (deflected_by_nearest) return false;
      continue;
    }
    // The same in the frame of the robot's motion over the after-fit span (robot_vel_over): a bounce off a robot
    // driving at 1-2 m/s, whose one velocity estimate is off by a share of that, still leaves slower than it came.
    if (!use_blocked && w_in > ec.control_max_speed_mps) {
      const Vec2 v_robot = robot_vel_over(*r, o);
      double w_in_fit = (before.vel_mps - v_robot).norm();
      if (before_short) w_in_fit = std::min(w_in_fit, (before_short->vel_mps - v_robot).norm());
      if ((vel_out - v_robot).norm() < ec.kick_max_restitution * w_in_fit + 0.25 * ec.kick_min_dv_mps) {
        if (deflected_by_nearest) return false;
        continue;
      }
    }
    // Squeezed out between the robot nearest the ball and another: theirs, not a kick by a robot farther away.
    if (squeezed(*r, pos, vel_out, o.index)) {
      if (ri == 0) return false;
      continue;
    }
    std::optional<ChipFit> chip;
    if (r->oriented) {
      // A kicker sits at the robot's front and kicks along its heading; a ball pushed by the body does not.
      // A ball that sat at the front of a robot alone at the ball before the onset (in the dribbler: robot
      // radius plus ball radius from the centre, plus kFrontSlackM of vision noise, moving with the robot for
      // every detection of the last kHeldS, at least three, or hidden in the dribbler) was kicked from there
      // even when it leaves up to kick_front_max_heading_error_rad off the heading (off-centre on the kicker
      // plate, at the field boundary, a chip seen by two cameras), as long as it leaves away from the robot. A
      // ball meeting the front at speed and deflected off it did not sit there; a ball between two robots (a
      // contest, a reception next to an opponent) may leave in any direction without a kick.
      auto at_front_of = [&](const Vec2& ball, const Vec2& robot) {
        const Vec2 rel = ball - robot;
        return rel.norm() <= field.max_robot_radius_m + field.ball_radius_m + kFrontSlackM && rel.norm() > 1e-6 &&
               heading.dot(rel.normalized()) >= std::cos(ec.kick_max_heading_error_rad) && dir.dot(rel) > 0.0;
      };
      const bool alone = ri == 0 && (near.size() < 2 || near[1].first > ec.kick_robot_distance_m);
      // Next to a second robot, only a kick turned at once by that robot's hull (kick_glanced_off) leaves off the
      // heading; it needs the ball held at the front as a robot alone at the ball does.
      const bool may_glance = !alone && !use_blocked && heading.dot(dir) < std::cos(ec.kick_max_heading_error_rad);
      bool at_front = (alone || may_glance) && w_in <= ec.control_max_speed_mps;
      if (at_front && hidden_before) {
        at_front = at_front_of(pos, r->pos_m);
      } else if (at_front) {
        int held = 0;
        for (size_t i = o.index; i-- > 0 && k.t_s - window[i].ball.t_s <= kHeldS;) {
          const Vec2 robot_then = r->pos_m - r->vel_mps * (k.t_s - window[i].ball.t_s);  // back along its velocity
          if (!at_front_of(window[i].ball.measured_m, robot_then)) at_front = false;
          ++held;
        }
        at_front = at_front && held >= 3;
      }
      glanced = at_front && !alone && kick_glanced_off(*r, heading, pos, vel_out, dir, o.index);
      at_front = at_front && (alone || glanced);
      const double max_error = at_front ? ec.kick_front_max_heading_error_rad : ec.kick_max_heading_error_rad;
      // Seen off the heading (beyond the cone of a flat kick): a chip along it, which each camera sees moving
      // away from it, when the views fit one (no steeper than a chip kicker lifts it); its fitted motion then stands
      // for the ball's. A chip takes precedence over the wide cone, which would keep the projected direction.
      if (!use_blocked && heading.dot(dir) < std::cos(ec.kick_max_heading_error_rad)) {
        chip = chip_along_heading(o, *r, heading);
      }
      if (chip) {
        vel_out = chip->vel_mps;
        dir = vel_out.normalized();
      } else if (heading.dot(dir) < std::cos(max_error)) {
        if (deflected_by_nearest) return false;
        continue;
      }
      // A ball arriving at the robot (faster in its frame than a controlled ball) and leaving off its heading
      // in its frame was deflected: the hull reverses only the motion along its normal and keeps the rest, while
      // a kicker sends the ball along its heading in its own frame (a moving kicker adds its velocity). A ball
      // slower than that may sit in the dribbler, off-centre on the kicker plate (the cone above applies).
      if (w_in > ec.control_max_speed_mps && !use_blocked && w_out > 1e-9 &&
          heading.dot((vel_out - r->vel_mps) / w_out) < std::cos(max_error)) {
        if (deflected_by_nearest) return false;
        continue;
      }
      // A kicker adds speed along its heading in its own frame; a push moves the ball with the robot.
      if ((vel_out - r->vel_mps).dot(heading) < ec.kick_min_dv_mps) continue;
      if (!use_blocked && (vel_out - robot_vel_over(*r, o)).dot(heading) < ec.kick_min_dv_mps) continue;
      // A robot kicks only a ball at its front, where its kicker sits (bearing within kick_max_heading_error_rad
      // of its heading), the nearest robot too: a ball squeezed at its side by a second robot or pushed along a
      // wall leaves along its heading without a kick.
      if (heading.dot((pos - r->pos_m).normalized()) < std::cos(ec.kick_max_heading_error_rad)) continue;
    } else if (ri > 0) {
      continue;  // without orientations, nothing says that the second robot kicked
    }
    k.team = r->team;
    k.robot_id = r->id;
    k.pos_m = pos;
    k.t_s = t_s;
    if (chip) {
      k.chipped = true;
      k.dir = dir;
      k.speed_mps = chip->vel_mps.norm();
      k.chip_vz_mps = chip->vz_mps;
    }
    if (use_blocked) {
      // The one step is short and noisy: the kicker kicks along its heading; the speed is a lower bound.
      k.blocked = true;
      k.dir = dir;
      k.speed_mps = blocked->vel_mps.norm();
      k.t_s = window[blocked->index].ball.t_s;
      k.pos_m = window[blocked->index].ball.measured_m;
    } else if (glanced) {
      // Turned at once by the other robot: the kick went along the heading, at least as fast as the ball leaves.
      k.blocked = true;
      k.dir = heading;
    }
    return true;
  }
  return false;
}

bool MatchAnalyzer::Impl::touched_at_front(const RobotEstimate& b, size_t onset) const {
  const EventConfig& ec = config.events;
  double sum_m = 0.0;
  int n = 0;
  for (size_t i = onset; i-- > 0 && window[onset].ball.t_s - window[i].ball.t_s <= kHeldS;) {
    const RobotEstimate* q = find_robot(window[i].robots, b.team, b.id);
    if (!q || !q->oriented) return false;
    const Vec2 rel = window[i].ball.measured_m - q->pos_m;
    const Vec2 heading(std::cos(q->orientation_rad), std::sin(q->orientation_rad));
    if (rel.norm() < 1e-6 || heading.dot(rel.normalized()) < std::cos(ec.kick_max_heading_error_rad)) return false;
    sum_m += rel.norm();
    ++n;
  }
  if (n < 3) return false;
  const double sigma_m =
      std::hypot(config.tracking.ball_meas_noise_m, config.tracking.robot_meas_noise_m) / std::sqrt(n);
  return sum_m / n <= field.max_robot_radius_m + field.ball_radius_m + 3.0 * sigma_m;
}

bool MatchAnalyzer::Impl::squeezed(const RobotEstimate& r, const Vec2& pos, const Vec2& vel_out, size_t onset) const {
  const EventConfig& ec = config.events;
  return std::any_of(window[onset].robots.begin(), window[onset].robots.end(), [&](const RobotEstimate& b) {
    if ((b.team == r.team && b.id == r.id) || (pos - b.pos_m).norm() > ec.touch_distance_m) return false;
    // Their closing speed: how fast the gap between their centres shrinks.
    const Vec2 apart = b.pos_m - r.pos_m;
    const double closing_mps =
        apart.norm() > 1e-6 ? std::max(0.0, -(b.vel_mps - r.vel_mps).dot(apart.normalized())) : 0.0;
    const double squeeze_mps = (1.0 + ec.kick_max_restitution) * closing_mps + ec.kick_min_dv_mps;
    return (vel_out - r.vel_mps).norm() < squeeze_mps;
  });
}

bool MatchAnalyzer::Impl::kick_glanced_off(const RobotEstimate& r, const Vec2& heading, const Vec2& pos,
                                           const Vec2& vel_out, const Vec2& dir, size_t onset) const {
  const EventConfig& ec = config.events;
  const Sample& s = window[onset];
  bool met = false;
  for (const RobotEstimate& b : s.robots) {
    const Vec2 rel = pos - b.pos_m;
    if ((b.team == r.team && b.id == r.id) || rel.norm() > ec.kick_robot_distance_m) continue;
    if (touched_at_front(b, onset)) return false;  // a contest: either may have kicked
    if (rel.norm() > ec.touch_distance_m || rel.norm() < 1e-6) continue;
    if (b.oriented) {
      const Vec2 b_heading(std::cos(b.orientation_rad), std::sin(b.orientation_rad));
      const double c = std::cos(ec.kick_max_heading_error_rad);
      if (b_heading.dot(rel.normalized()) >= c && b_heading.dot(dir) >= c) return false;  // its own kick
    }
    // Turned towards that robot's normal, and faster in the kicker's frame than a squeeze between the two.
    const double squeeze_mps = (1.0 + ec.kick_max_restitution) * (r.vel_mps - b.vel_mps).norm() + ec.kick_min_dv_mps;
    if ((dir - heading).dot(rel.normalized()) > 0.0 && (vel_out - r.vel_mps).norm() >= squeeze_mps) met = true;
  }
  return met;
}

std::optional<MatchAnalyzer::Impl::ChipFit> MatchAnalyzer::Impl::chip_along_heading(const Onset& o,
                                                                                    const RobotEstimate& kicker,
                                                                                    const Vec2& heading) const {
  const EventConfig& ec = config.events;
  const Vec2 robot_vel_mps = kicker.vel_mps;
  if (camera_centres.empty() || o.index == 0) return std::nullopt;
  struct Seen {
    double t_s;
    Vec2 pos_m;
    Vec3 camera_m;
  };
  std::vector<Seen> seen;
  const double t_onset = window[o.index].ball.t_s;
  for (size_t i = o.index; i < window.size() && window[i].ball.t_s - t_onset <= ec.fit_window_s + 1e-9; ++i) {
    const auto cam = camera_centres.find(window[i].ball.camera_id);
    if (cam == camera_centres.end()) return std::nullopt;
    seen.push_back(Seen{window[i].ball.t_s, window[i].ball.measured_m, cam->second});
  }
  if (seen.size() < kChipMinDetections) return std::nullopt;
  const Vec2 normal(-heading.y(), heading.x());
  const double t_before = window[o.index - 1].ball.t_s;
  std::optional<ChipFit> best;
  double best_ms = 1e18;  // mean squared residual (m^2)
  for (int li = 0; li <= 4; ++li) {
    const double launch_s = t_before + (t_onset - t_before) * li / 4.0;
    for (double vz = 0.0; vz <= config.tracking.ball_max_speed_mps + 1e-9; vz += 0.05) {
      // Each detection back along its camera's ray to the chip's height then, less the kicker's motion: on the
      // line p0 + a heading t. Across the heading the line is p0's component (a mean), along it a line fit.
      double sn = 0, snn = 0, st = 0, stt = 0, sh = 0, sth = 0, shh = 0;
      for (const Seen& d : seen) {
        const double t = d.t_s - launch_s;
        const double z = std::max(0.0, vz * t - 0.5 * kGravityMps2 * t * t);
        const double h_cam = d.camera_m.z();
        const Vec2 c(d.camera_m.x(), d.camera_m.y());
        const Vec2 b = c + (d.pos_m - c) * ((h_cam - std::min(z, 0.99 * h_cam)) / h_cam) - robot_vel_mps * t;
        const double yn = b.dot(normal), yh = b.dot(heading);
        sn += yn, snn += yn * yn, st += t, stt += t * t, sh += yh, sth += t * yh, shh += yh * yh;
      }
      const double n = static_cast<double>(seen.size());
      const double var_t = stt - st * st / n;
      if (var_t <= 1e-12) return std::nullopt;
      const double a = (sth - st * sh / n) / var_t;
      const double rss = (snn - sn * sn / n) + (shh - sh * sh / n) - a * (sth - st * sh / n);
      if (rss / n < best_ms) best_ms = rss / n, best = ChipFit{robot_vel_mps + a * heading, vz, launch_s};
    }
  }
  const double sigma = config.tracking.ball_meas_noise_m;
  if (!best || best_ms > kChipFitSigmas * kChipFitSigmas * sigma * sigma) return std::nullopt;
  const double gain_mps = (best->vel_mps - robot_vel_mps).dot(heading);
  if (best->vz_mps < ec.kick_min_dv_mps || gain_mps < ec.kick_min_dv_mps) return std::nullopt;
  if (best->vz_mps > kChipMaxRiseOverGain * gain_mps) return std::nullopt;
  return best;
}

bool MatchAnalyzer::Impl::met_wall(size_t idx, size_t onset) const {
  const Rect w = field.wall_area();
  const double reach_m = field.ball_radius_m + kFrontSlackM;
  // A geometry without a boundary beyond the lines (a log that sends a width of 0) names no wall: a ball at the
  // field lines is in play there.
  const bool side_walls = field.boundary_width_m > reach_m, end_walls = field.boundary_goal_line_m > reach_m;
  const auto at_wall = [&](const Vec2& p) {
    return (end_walls && std::min(p.x() - w.min_m.x(), w.max_m.x() - p.x()) <= reach_m) ||
           (side_walls && std::min(p.y() - w.min_m.y(), w.max_m.y() - p.y()) <= reach_m);
  };
  const double from_s = window[idx].ball.t_s - config.events.fit_window_s;
  for (size_t i = idx + 1; i-- > 0 && window[i].ball.t_s >= from_s;) {
    if (at_wall(window[i].ball.measured_m)) return true;
  }
  const double to_s = window[onset].ball.t_s + config.events.fit_window_s;
  for (size_t i = idx + 1; i < window.size() && window[i].ball.t_s <= to_s; ++i) {
    if (at_wall(window[i].ball.measured_m)) return true;
  }
  return false;
}

bool MatchAnalyzer::Impl::jumped(const Onset& o) const {
  const EventConfig& ec = config.events;
  const double t0 = window[o.index].ball.t_s;
  for (size_t i = o.index; i + 1 < window.size() && window[i + 1].ball.t_s - t0 <= o.span_s + 1e-9; ++i) {
    const Sample& a = window[i];
    const Sample& b = window[i + 1];
    const double dt = b.ball.t_s - a.ball.t_s;
    if (dt <= 0.0 || (b.ball.measured_m - a.ball.measured_m).norm() < ec.kick_min_speed_mps * dt) continue;
    // At rest: the fit from the step's end no faster than kStepNoiseSigmas times its velocity noise (one
    // detection's noise over the root of the sum of squared time offsets from the fit's mean time).
    size_t last = i + 1;
    while (last + 1 < window.size() && window[last + 1].ball.t_s - b.ball.t_s <= ec.fit_window_s) ++last;
    if (last < i + 3) continue;
    const LineFit rest = fit_line(window, i + 1, last, b.ball.t_s);
    double mean_t = 0.0;
    for (size_t j = i + 1; j <= last; ++j) mean_t += window[j].ball.t_s - b.ball.t_s;
    mean_t /= static_cast<double>(rest.n);
    double sxx = 0.0;
    for (size_t j = i + 1; j <= last; ++j) sxx += std::pow(window[j].ball.t_s - b.ball.t_s - mean_t, 2);
    if (sxx <= 0.0 || rest.vel_mps.norm() >= kStepNoiseSigmas * config.tracking.ball_meas_noise_m / std::sqrt(sxx)) {
      continue;
    }
    const Vec2& p = b.ball.measured_m;
    if (std::abs(p.x()) > field.half_length()) continue;  // in the goal: its frame stops the ball
    double d = 1e18;
    if (nearest_robot(b.robots, p, &d) && d <= ec.touch_distance_m) continue;
    return true;
  }
  return false;
}

Vec2 MatchAnalyzer::Impl::robot_vel_over(const RobotEstimate& r, const Onset& o) const {
  const RobotLine line = robot_line(r, o.index, window[o.index].ball.t_s, o.span_s + 1e-9);
  return line.samples >= 3 && line.fitted ? line.vel_mps : r.vel_mps;
}

bool MatchAnalyzer::Impl::repeats_last_kick(const Kick& k) const {
  if (raw.kicks.empty()) return false;
  const Kick& prev = raw.kicks.back();
  return k.t_s - prev.t_s < config.events.kick_refractory_s && prev.team == k.team && prev.robot_id == k.robot_id;
}

bool MatchAnalyzer::Impl::emit_kick(const KickCandidate& cand) {
  const EventConfig& ec = config.events;
  const auto idx = index_of(cand.seq);
  if (!idx) return false;
  const Onset o = refine_onset(*idx);
  const std::optional<BlockedStep> blocked = find_blocked_step(*idx, o);
  if (met_wall(*idx, o.index)) return false;
  if (!window[o.index].robots.empty() && jumped(o)) return false;
  const Sample& s = window[o.index];
  Kick k;
  k.t_s = s.ball.t_s;
  k.pos_m = o.after.pos_m;
  k.dir = o.after.vel_mps.normalized();
  k.speed_mps = kick_speed(o.after, o.span_s);
  // Faster than any ball can be kicked (SSL limit 6.5 m/s): a jump between two candidates, not a kick.
  if (k.speed_mps > config.tracking.ball_max_speed_mps) return false;
  for (size_t i = o.index; i < window.size() && window[i].ball.t_s - k.t_s <= 3 * ec.fit_window_s; ++i) {
    if (window[i].ball.z_m && *window[i].ball.z_m >= ec.chip_min_height_m) k.chipped = true;
  }
  const bool kicked = !s.robots.empty() && choose_kicker(*idx, o, blocked, k);
  // A kick into a robot: the kicker is the robot whose front the ball left (the after-fit shows what the blocker
  // did with it), and the kick is its step, unless the fits credit that robot with a kick at least as fast as
  // the step (by the margin of find_blocked_step: a fit over a ball stopped at the blocker is slower).
  const std::optional<KickIntoRobot> into = s.robots.empty() ? std::nullopt : find_kick_into_robot(*idx);
  if (into && !(kicked && k.team == into->kicker.team && k.robot_id == into->kicker.id &&
                1.2 * k.speed_mps >= into->vel_mps.norm())) {
    const Vec2 heading(std::cos(into->kicker.orientation_rad), std::sin(into->kicker.orientation_rad));
    k.team = into->kicker.team;
    k.robot_id = into->kicker.id;
    k.t_s = window[into->from].ball.t_s;
    k.pos_m = window[into->from].ball.measured_m;
    k.dir = heading;
    k.speed_mps = into->vel_mps.norm();
    k.blocked = true;
  } else if (!kicked && !s.robots.empty()) {
    return false;
  }
  last_kick_s = cand.t_s;
  if (repeats_last_kick(k)) return true;
  for (const auto& r : s.robots) k.robots.push_back(RobotSnapshot{r.team, r.id, r.pos_m, r.vel_mps});
  raw.kicks.push_back(std::move(k));
  return true;
}

void MatchAnalyzer::Impl::update_contact(const Sample& s, bool flush) {
  const EventConfig& ec = config.events;
  const Vec2 p = s.ball.pos_m;
  if (contact) {
    const RobotEstimate* r = find_robot(s.robots, contact->team, contact->id);
    double d_other = 0;
    const RobotEstimate* other_r = nearest_robot(s.robots, p, &d_other);
    const double d = r ? (r->pos_m - p).norm() : 1e18;
    const bool released =
        d > ec.release_distance_m || (other_r != r && d_other < ec.touch_distance_m && d > ec.touch_distance_m);
    if (released || flush) {
      pending_contacts.push_back(*contact);
      contact.reset();
    } else {
      const double dt = s.ball.t_s - contact->last_t_s;
      if (r && (s.ball.vel_mps - r->vel_mps).norm() < ec.control_max_speed_mps && dt < 0.2) {
        contact->slow_s += dt;
        if (contact->slow_s >= ec.control_min_s) contact->controlled = true;
      } else {
        contact->slow_s = 0.0;
      }
      contact->last_t_s = s.ball.t_s;
      if (d <= ec.touch_distance_m) contact->t_last_s = s.ball.t_s;
    }
  }
  if (!contact && !flush) {
    double d = 0;
    const RobotEstimate* r = nearest_robot(s.robots, p, &d);
    if (r && d < ec.touch_distance_m) {
      const auto idx = index_of(s.seq);
      Contact c{r->team, r->id, s.ball.t_s, s.ball.t_s, p, 0.0, s.ball.t_s, false, Vec2::Zero()};
      if (idx && *idx > 0) c.v_before = fit_before(*idx - 1).vel_mps;
      contact = c;
    }
  }
}

void MatchAnalyzer::Impl::finalize_contacts(double t_now, bool flush) {
  const EventConfig& ec = config.events;
  std::erase_if(pending_contacts, [&](const Contact& c) {
    if (!flush && t_now - c.t_last_s < ec.fit_window_s) return false;
    // Velocity after the contact: a fit from the first sample after its end.
    Vec2 v_after = c.v_before;
    for (size_t i = 0; i < window.size(); ++i) {
      if (window[i].ball.t_s > c.t_last_s) {
        v_after = fit_after(i).vel_mps;
        break;
      }
    }
    const bool kicked = std::any_of(raw.kicks.rbegin(), raw.kicks.rend(), [&](const Kick& k) {
      return k.team == c.team && k.robot_id == c.id && k.t_s >= c.t_start_s - ec.fit_window_s &&
             k.t_s <= c.t_last_s + ec.fit_window_s;
    });
    // The ball decelerates by itself (at most the sliding deceleration) between the two fits, which lie half a
    // window before the contact and half a window after it.
    const double speed_before = c.v_before.norm();
    const double gap_s = c.t_last_s - c.t_start_s + ec.fit_window_s;
    const Vec2 v_expected =
        speed_before > 1e-9
            ? Vec2(c.v_before *
                   (std::max(0.0, speed_before - std::abs(ball_model.acc_slide_mps2) * gap_s) / speed_before))
            : Vec2::Zero();
    const double dv = std::min((v_after - c.v_before).norm(), (v_after - v_expected).norm());
    if (c.controlled || kicked || dv >= ec.touch_min_dv_mps) {
      raw.touches.push_back(Touch{c.t_start_s, c.t_last_s, c.team, c.id, c.pos_m, c.controlled});
    }
    return true;
  });
}

void MatchAnalyzer::Impl::update_ball_regions(const Sample& s) {
  const Vec2 p = s.ball.pos_m;
  const double hl = field.half_length(), hw = field.half_width();
  const double r = field.ball_radius_m;
  const bool inside = std::abs(p.x()) <= hl + r && std::abs(p.y()) <= hw + r;
  if (ball_inside && !inside && last_ball_pos) {
    BallOut out;
    out.t_s = s.ball.t_s;
    const Vec2 q = *last_ball_pos;
    if (std::abs(p.x()) > hl + r) {
      out.side = p.x() > 0 ? 1 : -1;
      const double xl = out.side * hl;
      const double a = std::abs(p.x() - q.x()) > 1e-9 ? (xl - q.x()) / (p.x() - q.x()) : 1.0;
      out.pos_m = q + std::clamp(a, 0.0, 1.0) * (p - q);
      out.between_posts = std::abs(out.pos_m.y()) <= 0.5 * field.goal_width_m;
    } else {
      out.side = 0;
      out.pos_m = p;
    }
    raw.outs.push_back(out);
  }
  ball_inside = inside;
  last_ball_pos = p;

  const double third = field.length_m / 6.0;
  const int side = p.x() > third ? 1 : p.x() < -third ? -1 : 0;
  if (side != third_side) {
    if (third_side != 0) raw.visits.push_back(ThirdVisit{third_side, third_enter_s, s.ball.t_s});
    third_side = side;
    third_enter_s = s.ball.t_s;
  }
}

void MatchAnalyzer::Impl::sample_running_play(const Sample& s) {
  const double t = s.ball.t_s;
  if (config.sampling.tracked_sample_hz > 0 && t >= next_tracked_s) {
    const double period = 1.0 / config.sampling.tracked_sample_hz;
    next_tracked_s = next_tracked_s + period < t ? t + period : next_tracked_s + period;
    auto put = [&](const TrackedSample& ts) {
      if (tracked_sink) {
        tracked_sink(ts);
      } else {
        result.tracked.push_back(ts);
      }
    };
    put(TrackedSample{t, TeamColor::kUnknown, 0, s.ball.pos_m, s.ball.vel_mps});
    for (const auto& r : s.robots) put(TrackedSample{t, r.team, r.id, r.pos_m, r.vel_mps});
  }
  if (!running || config.sampling.offside_sample_hz <= 0 || t < next_offside_s) return;
  const double period = 1.0 / config.sampling.offside_sample_hz;
  next_offside_s = next_offside_s + period < t ? t + period : next_offside_s + period;
  for (TeamColor defending : {TeamColor::kYellow, TeamColor::kBlue}) {
    const int dir = current_attack_dir(other(defending));
    std::vector<double> xs;
    for (const auto& r : s.robots) {
      if (r.team == defending) xs.push_back(FieldGeometry::to_attack_frame(r.pos_m, dir).x());
    }
    if (xs.size() < 2) continue;
    std::sort(xs.begin(), xs.end(), std::greater<>());
    const OffsideSample o{t, defending, xs[1]};
    if (offside_sink) {
      offside_sink(o);
    } else {
      result.offside_samples.push_back(o);
    }
  }
}

MatchAnalyzer::MatchAnalyzer(const AnalysisConfig& config) : impl_(std::make_unique<Impl>(config)) {}
MatchAnalyzer::~MatchAnalyzer() = default;
MatchAnalyzer::MatchAnalyzer(MatchAnalyzer&&) noexcept = default;
MatchAnalyzer& MatchAnalyzer::operator=(MatchAnalyzer&&) noexcept = default;

void MatchAnalyzer::add_geometry(const GeometryPacket& geometry) {
  if (geometry.field.length_m > 0 && geometry.field.width_m > 0) impl_->field = geometry.field;
  if (geometry.ball_model) impl_->ball_model = *geometry.ball_model;
  for (const CameraCalibration& c : geometry.calibrations) {
    if (c.derived_camera_world_t_m && c.derived_camera_world_t_m->z() > 0.0) {
      impl_->camera_centres[c.camera_id] = *c.derived_camera_world_t_m;
    }
  }
}

void MatchAnalyzer::set_tracked_sink(std::function<void(const TrackedSample&)> sink) {
  impl_->tracked_sink = std::move(sink);
}

void MatchAnalyzer::set_offside_sink(std::function<void(const OffsideSample&)> sink) {
  impl_->offside_sink = std::move(sink);
}

void MatchAnalyzer::add_detection(const DetectionFrame& frame) {
  Impl& m = *impl_;
  ++m.result.stats.detection_frames;
  const auto analyse = [&m](const DetectionFrame& f) { m.analyse_detection(f); };
  if (m.let_through(m.detection_ahead, frame, frame.t_capture_s, analyse)) m.analyse_detection(frame);
}

void MatchAnalyzer::Impl::analyse_detection(const DetectionFrame& frame) {
  Impl& m = *this;
  const double t = frame.t_capture_s;
  if (!m.gate.now_s()) m.result.info.t_first_s = t;
  const bool tracker_drives = m.gate.on_detection(t);
  m.result.info.t_last_s = std::max(m.result.info.t_last_s, t);
  // While tracker packets drive the analysis the raw trackers stay idle (they were half of the analysis time
  // of a log with a tracker); after the fallback they pick the objects up from the next detections.
  if (tracker_drives || m.skip_step_back(t, m.latest_detection_s)) return;
  m.robots.add_frame(t, frame.robots);
  // The robots say where the ball may have been kicked (the ball tracker opens its gates there).
  std::vector<RobotEstimate> robots_now;
  if (!m.spare_robots.empty()) {
    robots_now = std::move(m.spare_robots.back());
    m.spare_robots.pop_back();
  }
  m.robots.robots_at(t, robots_now);
  auto ball = m.balls.add_frame(t, frame.balls, robots_now, frame.camera_id);
  m.result.stats.ball_candidates_rejected = m.balls.rejected();
  if (!ball) {
    if (m.spare_robots.size() < 8) m.spare_robots.push_back(std::move(robots_now));
    return;
  }
  Sample s;
  s.ball = *ball;
  s.robots = std::move(robots_now);
  m.on_sample(std::move(s));
}

void MatchAnalyzer::add_tracked(const TrackedFrame& frame) {
  Impl& m = *impl_;
  ++m.result.stats.tracked_frames;
  if (!m.gate.in_use(frame)) return;  // not used, or not the tracker in use
  const auto analyse = [&m](const TrackedFrame& f) { m.analyse_tracked(f); };
  if (m.let_through(m.tracked_ahead, frame, frame.t_s, analyse)) m.analyse_tracked(frame);
}

void MatchAnalyzer::Impl::analyse_tracked(const TrackedFrame& frame) {
  Impl& m = *this;
  const bool first = !m.gate.now_s();
  m.gate.on_tracked(frame);
  const double t = frame.t_s;
  if (m.skip_step_back(t, m.tracked_ahead.latest_s)) return;
  if (first) m.result.info.t_first_s = t;
  m.result.info.t_last_s = std::max(m.result.info.t_last_s, t);
  if (frame.balls.empty()) return;
  Sample s;
  const TrackedBall& b = frame.balls.front();
  s.ball.t_s = t;
  s.ball.pos_m = b.pos_m.head<2>();
  s.ball.measured_m = s.ball.pos_m;
  s.ball.vel_mps = b.vel_mps ? Vec2(b.vel_mps->head<2>()) : Vec2::Zero();
  s.ball.z_m = b.pos_m.z();
  if (!m.spare_robots.empty()) {
    s.robots = std::move(m.spare_robots.back());
    m.spare_robots.pop_back();
    s.robots.clear();
  }
  s.robots.reserve(frame.robots.size());
  for (const auto& r : frame.robots) {
    s.robots.push_back(
        RobotEstimate{r.team, r.id, t, r.pos_m, r.vel_mps.value_or(Vec2::Zero()), r.orientation_rad, true});
  }
  const auto by_team_and_id = [](const RobotEstimate& a, const RobotEstimate& c) {
    return a.team != c.team ? a.team < c.team : a.id < c.id;
  };
  if (!std::is_sorted(s.robots.begin(), s.robots.end(), by_team_and_id)) {
    std::sort(s.robots.begin(), s.robots.end(), by_team_and_id);
  }
  m.on_sample(std::move(s));
}

bool MatchAnalyzer::add_referee(const RefereeMessage& msg) {
  Impl& m = *impl_;
  ++m.result.stats.referee_messages;
  // The referee's own clock (the game controller's machine, not the vision's) going back: skipped like frames
  // (see skip_step_back), or a joined log would count its scores and commands again.
  // A packet time far ahead is the referee's clock only once the next message follows it; until then the
  // message is used and the clock stays (a single bad timestamp would make every later message a step back).
  const bool far_ahead = m.latest_referee_s && msg.packet_t_s - *m.latest_referee_s > kMaxAheadS;
  const bool confirms = m.referee_ahead_s && msg.packet_t_s >= *m.referee_ahead_s - kMaxStepBackS &&
                        msg.packet_t_s - *m.referee_ahead_s <= kMaxAheadS;
  if (m.referee_ahead_s && !confirms) ++m.result.stats.referee_far_ahead;
  m.referee_ahead_s.reset();
  if (far_ahead && !confirms) {
    m.referee_ahead_s = msg.packet_t_s;
  } else if (step_back(m.latest_referee_s, msg.packet_t_s)) {
    ++m.result.stats.referee_back_in_time;
    return false;
  }
  m.raw.have_referee = true;
  const double t = m.gate.now_s().value_or(msg.packet_t_s);
  MatchInfo& info = m.result.info;
  info.yellow_name = msg.yellow.name;
  info.blue_name = msg.blue.name;
  info.yellow_score = msg.yellow.score;
  info.blue_score = msg.blue.score;
  if (!m.gate.now_s() && info.t_first_s == 0.0) info.t_first_s = t;

  auto score_change = [&](std::optional<uint32_t>& prev, uint32_t now, TeamColor team) {
    if (prev && now != *prev) {
      const int delta = static_cast<int>(now) - static_cast<int>(*prev);
      const int step = delta > 0 ? 1 : -1;
      for (int i = 0; i != delta; i += step) m.raw.scores.push_back(ScoreChange{t, team, step});
    }
    prev = now;
  };
  score_change(m.yellow_score, msg.yellow.score, TeamColor::kYellow);
  score_change(m.blue_score, msg.blue.score, TeamColor::kBlue);

  if (msg.blue_team_on_positive_half && msg.blue_team_on_positive_half != m.blue_on_positive) {
    m.blue_on_positive = msg.blue_team_on_positive_half;
    m.raw.sides.push_back(SidesChange{t, *msg.blue_team_on_positive_half});
  }
  if (!m.have_keepers || msg.yellow.goalkeeper != m.yellow_keeper) {
    m.raw.goalkeepers.push_back(GoalkeeperChange{t, TeamColor::kYellow, msg.yellow.goalkeeper});
  }
  if (!m.have_keepers || msg.blue.goalkeeper != m.blue_keeper) {
    m.raw.goalkeepers.push_back(GoalkeeperChange{t, TeamColor::kBlue, msg.blue.goalkeeper});
  }
  m.have_keepers = true;
  m.yellow_keeper = msg.yellow.goalkeeper;
  m.blue_keeper = msg.blue.goalkeeper;

  if (!m.command_counter || *m.command_counter != msg.command_counter) {
    m.command_counter = msg.command_counter;
    m.command = msg.command;
    m.running = is_running_command(msg.command);
    RefereeCommandEvent ev;
    ev.t_s = t;
    ev.command = msg.command;
    ev.team = command_team(msg.command);
    ev.stage = msg.stage;
    if (m.last_ball_pos) ev.ball_pos_m = *m.last_ball_pos;
    ev.designated_pos_m = msg.designated_position_m;
    m.raw.commands.push_back(ev);
  }
  for (const auto& ge : msg.game_events) {
    std::string key = ge.id.value_or("");
    if (key.empty()) {
      key = std::to_string(static_cast<int>(ge.type)) + "@" +
            std::to_string(ge.created_t_s ? s_to_us(*ge.created_t_s) : int64_t{-1});
    }
    if (!m.seen_event_keys.insert(key).second) continue;
    m.raw.game_events.push_back(GameEventRecord{t, ge});
  }
  return true;
}

MatchResult MatchAnalyzer::finish() {
  Impl& m = *impl_;
  m.drop_held(m.tracked_ahead);
  m.drop_held(m.detection_ahead);
  if (m.referee_ahead_s) ++m.result.stats.referee_far_ahead;
  if (!m.window.empty()) {
    m.update_contact(m.window.back(), true);
    m.evaluate_kicks(true);
    m.finalize_contacts(m.window.back().ball.t_s, true);
    if (m.third_side != 0) {
      m.raw.visits.push_back(ThirdVisit{m.third_side, m.third_enter_s, m.window.back().ball.t_s});
    }
  }
  m.raw.inferred_blue_on_positive_half = m.side_evidence > 0.0;
  m.raw.t_last_s = m.result.info.t_last_s;
  MatchEvents events = analyze(m.raw, m.config, m.field);
  MatchResult out = std::move(m.result);
  out.info.field_kind = m.field.kind;
  out.kicks = std::move(events.kicks);
  out.touches = std::move(m.raw.touches);
  out.possessions = std::move(events.possessions);
  out.passes = std::move(events.passes);
  out.shots = std::move(events.shots);
  out.goals = std::move(events.goals);
  out.attack_starts = std::move(events.attack_starts);
  out.commands = std::move(m.raw.commands);
  out.game_events = std::move(m.raw.game_events);
  return out;
}

}  // namespace kickscope::analysis
