// Multi-camera tracking: raw detections of all cameras merged into one ball track and one track per robot.
//
// Each object is a constant-velocity Kalman filter on (x, y, vx, vy) with white-acceleration process noise
// (Bar-Shalom, "Estimation with Applications to Tracking", section 6.2.2). Ball candidates start their own
// tracks; only a track confirmed by several detections can be the ball, so isolated false candidates never
// are. Tracks survive missed detections up to a timeout (gaps are bridged by prediction), and the same
// object seen by two overlapping cameras updates one track.
//
// Kicks break the constant-velocity model: a ball at a robot may leave it at up to the fastest plausible ball
// speed at any moment, so the gate of a track last seen at a robot (at any place, where no robot is known) grows
// with that speed times the time since its last update (CMDragons and TIGERs open their gates the same way after a
// kick), and a detection at a robot's front that the ball could have reached since its last update starts a track that
// takes over at once (the kicked ball), falling back to the old track when the new one is not seen again while the old
// one is.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "kickscope/analyzer/config.h"
#include "kickscope/core/world.h"

namespace kickscope::analysis {

/// Constant-velocity Kalman filter in the plane. Units: m, m/s, s.
///
/// The covariance of (x, y, vx, vy) never couples the axes (the model, the measurement noise and every
/// initial covariance are per axis), so it is held as one 2x2 block (position, velocity) per axis. Each element
/// is computed with the same operations, in the same order, as the 4x4 products would compute it; the terms those
/// products add from the zero cross-axis elements are zeros and leave the sums unchanged, so the estimates are
/// the 4x4 filter's bit for bit (tracking_test compares the two).
class KalmanCv {
 public:
  KalmanCv() = default;
  KalmanCv(double t_s, const Vec2& pos_m, double meas_noise_m, double accel_noise_mps2);

  /// Predicts the state to t_s; times earlier than the filter's time leave it unchanged (out-of-order
  /// cameras are treated as simultaneous).
  void predict(double t_s);
  /// Measurement update with a position (nis() gives the normalised innovation squared before it).
  void update(const Vec2& pos_m);
  /// Normalised innovation squared of a measurement against the current prediction.
  double nis(const Vec2& pos_m) const;
  /// Makes the velocity uncertain again (after a kick the model does not hold).
  void inflate_velocity(double vel_sigma_mps);

  Vec2 pos_m() const { return x_.head<2>(); }
  /// The position predict(t_s) would give, without predicting the covariance (the velocity stays vel_mps()).
  Vec2 pos_at(double t_s) const {
    const double dt = t_s - t_s_;
    if (dt <= 0.0) return pos_m();
    return Vec2(x_(0) + dt * x_(2), x_(1) + dt * x_(3));
  }
  Vec2 vel_mps() const { return x_.tail<2>(); }
  double t_s() const { return t_s_; }
  double pos_sigma_m() const;

 private:
  /// One axis's covariance block: position-position, position-velocity, velocity-position, velocity-velocity
  /// (held as four elements: the update's symmetrisation leaves pv and vp a rounding apart).
  struct AxisCov {
    double pp = 1.0, pv = 0.0, vp = 0.0, vv = 1.0;
  };

  Eigen::Vector4d x_ = Eigen::Vector4d::Zero();
  AxisCov px_;  ///< x and vx
  AxisCov py_;  ///< y and vy
  double t_s_ = 0.0;
  double r_ = 1e-5;  ///< measurement variance, m^2
  double q_ = 1.0;   ///< acceleration spectral density, m^2/s^3
};

/// The estimate of the ball after an update.
struct BallEstimate {
  double t_s = 0.0;
  Vec2 pos_m = Vec2::Zero();
  Vec2 vel_mps = Vec2::Zero();
  Vec2 measured_m = Vec2::Zero();  ///< the raw detection that produced this estimate
  std::optional<double> z_m;       ///< height when the source reports it
  uint32_t camera_id = 0;          ///< the camera of that detection (0 for sources that name none)
};

/// A robot as the trackers see it: position, velocity and orientation at the time it was predicted to.
struct RobotEstimate {
  TeamColor team = TeamColor::kUnknown;
  uint32_t id = 0;
  double t_s = 0.0;  ///< time of the last detection
  Vec2 pos_m = Vec2::Zero();
  Vec2 vel_mps = Vec2::Zero();
  double orientation_rad = 0.0;  ///< unwrapped (continuous, not limited to [-pi, pi))
  bool oriented = false;         ///< the detections carried an orientation
};

/// Ball tracking with candidate tracks; feed it the ball detections of each camera frame in log order.
class BallTracker {
 public:
  explicit BallTracker(const TrackingConfig& config) : config_(config) {}

  /// Processes one camera frame's ball candidates; returns the ball estimate when the primary track was
  /// updated by one of them. `robots` (predicted to t_s) say where a ball may have been kicked. A second camera
  /// whose calibration puts the ball a few centimetres off is followed in the first camera's frame (take_view):
  /// the estimate's `measured_m` is the detection moved back by that offset.
  std::optional<BallEstimate> add_frame(double t_s, const std::vector<BallDetection>& balls,
                                        const std::vector<RobotEstimate>& robots = {}, uint32_t camera_id = 0);

  /// Number of candidate detections that were not used for the ball (false or secondary candidates).
  uint64_t rejected() const { return rejected_; }
  size_t track_count() const { return tracks_.size(); }

 private:
  struct Track {
    KalmanCv kf;
    int hits = 0;
    double last_update_s = 0.0;
    uint64_t id = 0;
    Vec2 last_meas_m = Vec2::Zero();
    bool kicked = false;            ///< born at a robot's front as the ball leaving it: the ball before confirmation
    std::optional<KalmanCv> prior;  ///< the filter predicted to last_update_s, before that update (none: born then)
    Vec2 view_m = Vec2::Zero();     ///< the raw detection of last_update_s
    Vec2 view_offset_m = Vec2::Zero();    ///< another camera's view minus the followed one's, at one moment
    std::optional<double> view_offset_s;  ///< when that offset was last seen
    int view_offset_hits = 0;             ///< consecutive moments that showed that offset (within noise)
  };
  /// How a detection relates to the views the track has followed: a new moment, or the moment of the last update
  /// seen again by the camera the track follows (redo that update with it) or by the other one (no new motion).
  struct View {
    enum Kind { kNewMoment, kFollowedAgain, kOtherAgain };
    Vec2 pos_m;  ///< the detection in the frame of the camera the track follows
    Kind kind = kNewMoment;
  };
  /// Classifies `pos_m` at t_s for `track` and keeps the offset between two cameras' views. A detection under
  /// 5 ms after the last update and within 0.1 m of its view is that moment seen by a second camera; two views of
  /// one moment further apart than noise, at the same offset in two moments within 0.5 s, are two calibrations:
  /// from then on the other camera's views (alone, or of one moment) are moved back by that offset.
  static View take_view(Track& track, double t_s, const Vec2& pos_m);
  /// Whether `pos_m` may be the detection of `track` at t_s: near its prediction, or, when its path since the
  /// last update passed a robot, within reach of a kick from that path.
  bool in_gate(const Track& track, double t_s, const Vec2& pos_m, const std::vector<RobotEstimate>& robots) const;

  TrackingConfig config_;
  std::vector<Track> tracks_;
  std::optional<uint64_t> primary_;
  std::optional<uint64_t> before_kick_;  ///< the primary track before a kicked track took over
  uint64_t next_id_ = 0;
  uint64_t rejected_ = 0;
};

/// Robot tracking by (team, id); detections without an id are ignored.
class RobotTracker {
 public:
  explicit RobotTracker(const TrackingConfig& config) : config_(config) {}

  /// Processes one camera frame's robots. A detection of a robot less than 5 ms after its last update is the
  /// same moment seen by another camera: it redoes that update (mean of the views, or the view the track
  /// follows where the cameras' calibrations disagree by more than noise) instead of moving the robot, and a
  /// later detection of the other camera alone is moved back by the offset between the two.
  void add_frame(double t_s, const std::vector<RobotDetection>& robots);
  /// Robots seen within the timeout, predicted to t_s; yellow before blue, ascending id.
  std::vector<RobotEstimate> robots_at(double t_s) const;
  /// The same into `out` (cleared first; its capacity is reused).
  void robots_at(double t_s, std::vector<RobotEstimate>& out) const;

 private:
  struct Track {
    TeamColor team = TeamColor::kUnknown;
    uint32_t id = 0;
    KalmanCv kf;
    double orientation_rad = 0.0;
    double last_update_s = 0.0;
    bool oriented = false;
    std::optional<KalmanCv> prior;      ///< the filter predicted to last_update_s, before that update (none: born then)
    Vec2 view_m = Vec2::Zero();         ///< the detection of last_update_s that the track follows (raw)
    Vec2 view_offset_m = Vec2::Zero();  ///< another camera's view minus the followed one's, at one moment
    std::optional<double> view_offset_s;  ///< when that offset was seen
  };
  TrackingConfig config_;
  std::vector<Track> tracks_;  ///< by team (yellow first), then ascending id: the order of robots_at
};

}  // namespace kickscope::analysis
