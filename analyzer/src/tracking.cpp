// Kalman tracking of the ball (candidate tracks, confirmation, gating) and of the robots (by team and id).
#include "kickscope/analyzer/tracking.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "kickscope/core/units.h"

namespace kickscope::analysis {

KalmanCv::KalmanCv(double t_s, const Vec2& pos_m, double meas_noise_m, double accel_noise_mps2)
    : t_s_(t_s), r_(meas_noise_m * meas_noise_m), q_(accel_noise_mps2 * accel_noise_mps2) {
  x_ << pos_m.x(), pos_m.y(), 0.0, 0.0;
  // Velocity unknown at birth: a few m/s covers a rolling ball and a driving robot.
  px_ = py_ = AxisCov{r_, 0.0, 0.0, 4.0};
}

void KalmanCv::predict(double t_s) {
  const double dt = t_s - t_s_;
  if (dt <= 0.0) return;
  // Discretised white-acceleration model, per axis q * [dt^3/3 dt^2/2; dt^2/2 dt].
  const double q11 = q_ * dt * dt * dt / 3.0;
  const double q12 = q_ * dt * dt / 2.0;
  const double q22 = q_ * dt;
  x_(0) += dt * x_(2);
  x_(1) += dt * x_(3);
  // P = F P F^T + Q with F = [1 dt; 0 1] per axis: A = F P, then A F^T.
  for (AxisCov* c : {&px_, &py_}) {
    const double a_pp = c->pp + dt * c->vp;
    const double a_pv = c->pv + dt * c->vv;
    c->pp = a_pp + dt * a_pv + q11;
    c->pv = a_pv + q12;
    c->vp = c->vp + dt * c->vv + q12;
    c->vv += q22;
  }
  t_s_ = t_s;
}

double KalmanCv::nis(const Vec2& pos_m) const {
  const Vec2 innovation = pos_m - x_.head<2>();
  // The innovation covariance is diagonal: S = diag(pp_x + r, pp_y + r).
  const double ix = innovation.x();
  const double iy = innovation.y();
  return ix * (ix / (px_.pp + r_)) + iy * (iy / (py_.pp + r_));
}

void KalmanCv::update(const Vec2& pos_m) {
  const Vec2 innovation = pos_m - x_.head<2>();
  // S = diag(sx, sy), inverted as the 2x2 inverse does it: through the determinant.
  const double sx = px_.pp + r_;
  const double sy = py_.pp + r_;
  const double inv_det = 1.0 / (sx * sy);
  const double inv_sx = sy * inv_det;
  const double inv_sy = sx * inv_det;
  const auto axis = [](AxisCov& c, double inv_s, double innovation_m, double& pos, double& vel) {
    // K = P H^T S^-1 (position and velocity gain), x += K innovation, P = (I - K H) P.
    const double k_p = c.pp * inv_s;
    const double k_v = c.vp * inv_s;
    pos += k_p * innovation_m;
    vel += k_v * innovation_m;
    const double pp = (1.0 - k_p) * c.pp;
    const double pv = (1.0 - k_p) * c.pv;
    const double vp = -k_v * c.pp + c.vp;
    const double vv = -k_v * c.pv + c.vv;
    // P = (P + P^T) / 2, written in place in column order: vp first, then pv from the new vp.
    c.pp = 0.5 * (pp + pp);
    c.vp = 0.5 * (vp + pv);
    c.pv = 0.5 * (pv + c.vp);
    c.vv = 0.5 * (vv + vv);
  };
  axis(px_, inv_sx, innovation.x(), x_(0), x_(2));
  axis(py_, inv_sy, innovation.y(), x_(1), x_(3));
}

void KalmanCv::inflate_velocity(double vel_sigma_mps) {
  px_.vv += vel_sigma_mps * vel_sigma_mps;
  py_.vv += vel_sigma_mps * vel_sigma_mps;
}

double KalmanCv::pos_sigma_m() const {
  return std::sqrt(0.5 * (px_.pp + py_.pp));
}

namespace {

/// Ball centre to robot centre within which a robot can touch or kick the ball: robot radius (0.09 m) plus
/// ball radius (0.0215 m) plus the dribbler's reach and a frame of relative motion.
constexpr double kKickReachM = 0.25;
/// One camera frame at 60 Hz and a little more: within it, ball_gate_m covers a ball kicked from rest at the
/// fastest plausible speed (8 m/s for 17 ms: 0.14 m); the kick gate is for the frames missed after a kick.
constexpr double kFrameS = 0.02;
/// A detection this close to a robot's centre and within kFrontConeRad of its heading lies at its front.
constexpr double kFrontM = 0.3;
constexpr double kFrontConeRad = 1.0;
/// Detections of a track more than this apart do not count towards its confirmation: a ball seen by a camera
/// is seen in consecutive frames (16 ms at 60 Hz, missed ones bridged), an object flickering in and out of
/// view (a reflection, a second ball-like object) is not.
constexpr double kConfirmGapS = 0.05;

/// Distance from p to the segment [a, b].
double segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double u = len2 > 1e-12 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + u * ab)).norm();
}

}  // namespace

bool BallTracker::in_gate(const Track& track, double t_s, const Vec2& pos_m,
                          const std::vector<RobotEstimate>& robots) const {
  // The gate covers one frame of motion; beyond a nominal frame interval (50 ms) it grows with the
  // fastest plausible ball so that a ball re-appearing after a gap is picked up again.
  const double since_s = std::max(0.0, t_s - track.last_update_s);
  const double silent_s = std::max(0.0, since_s - 0.05);
  const double gate = std::min(config_.ball_max_gate_m, config_.ball_gate_m + config_.ball_max_speed_mps * silent_s);
  if ((pos_m - track.kf.pos_m()).norm() <= gate) return true;
  // Kicked on the way: the path from the last detection to the prediction passed a robot, and the ball left
  // that path at most at the fastest plausible speed since the last update. Where no robot is known (a source
  // with the ball only), a robot may stand anywhere along it.
  const Vec2 from = track.last_meas_m, to = track.kf.pos_m();
  const bool passed_robot = robots.empty() || std::any_of(robots.begin(), robots.end(), [&](const RobotEstimate& r) {
                              return segment_distance(r.pos_m, from, to) <= kKickReachM;
                            });
  if (!passed_robot || since_s <= kFrameS) return false;
  const double kick_gate =
      std::min(config_.ball_max_gate_m, config_.ball_gate_m + config_.ball_max_speed_mps * since_s);
  return segment_distance(pos_m, from, to) <= kick_gate;
}

std::optional<BallEstimate> BallTracker::add_frame(double t_s, const std::vector<BallDetection>& balls,
                                                   const std::vector<RobotEstimate>& robots, uint32_t camera_id) {
  // Tracks silent for too long are dropped.
  std::erase_if(tracks_, [&](const Track& tr) { return t_s - tr.last_update_s > config_.ball_track_timeout_s; });
  const auto alive = [&](const std::optional<uint64_t>& id) {
    return id && std::any_of(tracks_.begin(), tracks_.end(), [&](const Track& tr) { return tr.id == *id; });
  };
  if (!alive(primary_)) primary_.reset();
  if (!alive(before_kick_)) before_kick_.reset();
  for (auto& tr : tracks_) tr.kf.predict(t_s);

  // Greedy nearest-neighbour association, one detection per track per frame.
  struct Pair {
    double d;
    size_t det;
    size_t track;
  };
  std::vector<Pair> pairs;
  std::vector<size_t> candidates;
  for (size_t i = 0; i < balls.size(); ++i) {
    if (balls[i].confidence < config_.ball_min_confidence) {
      ++rejected_;
      continue;
    }
    candidates.push_back(i);
    for (size_t j = 0; j < tracks_.size(); ++j) {
      if (in_gate(tracks_[j], t_s, balls[i].pos_m, robots)) {
        pairs.push_back({(balls[i].pos_m - tracks_[j].kf.pos_m()).norm(), i, j});
      }
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.d < b.d; });
  std::vector<bool> det_used(balls.size(), false);
  // The detection applied to each track in this frame (new tracks: the one they were born from).
  std::vector<std::optional<size_t>> track_det(tracks_.size());
  for (const auto& p : pairs) {
    if (det_used[p.det] || track_det[p.track]) continue;
    det_used[p.det] = true;
    track_det[p.track] = p.det;
    Track& tr = tracks_[p.track];
    const View view = take_view(tr, t_s, balls[p.det].pos_m);
    tr.last_meas_m = view.pos_m;
    if (view.kind == View::kOtherAgain) continue;  // the moment of the last update: no motion to add
    if (view.kind == View::kFollowedAgain) {
      tr.kf = *tr.prior;
      tr.kf.predict(t_s);
      tr.kf.update(view.pos_m);
      tr.last_update_s = t_s;
      tr.view_m = balls[p.det].pos_m;
      continue;
    }
    // A large innovation means the constant-velocity model broke (kick, bounce): re-open the velocity. Not
    // between detections less than half a frame apart: those are two cameras seeing the ball at once, whose
    // calibrations disagree by a centimetre or so (more for a ball in the air), and their difference over a
    // few milliseconds would read as a speed of metres per second.
    if (t_s - tr.last_update_s > 0.5 * kFrameS && tr.kf.nis(view.pos_m) > 16.0) tr.kf.inflate_velocity(3.0);
    tr.prior = tr.kf;
    tr.kf.update(view.pos_m);
    // Confirmation counts detections in consecutive frames only.
    tr.hits = t_s - tr.last_update_s <= kConfirmGapS ? tr.hits + 1 : std::max(tr.hits, 1);
    tr.last_update_s = t_s;
    tr.view_m = balls[p.det].pos_m;
  }

  // The primary track as it stands, and whether it is stale (silent for longer than ball_switch_s).
  const auto index_of = [&](const std::optional<uint64_t>& id) -> std::optional<size_t> {
    for (size_t j = 0; id && j < tracks_.size(); ++j) {
      if (tracks_[j].id == *id) return j;
    }
    return std::nullopt;
  };
  const std::optional<size_t> old_primary = index_of(primary_);
  const bool primary_updated = old_primary && track_det[*old_primary];
  // A confirmed track updated in this frame follows an object seen all along: when the primary is stale it
  // takes over as before, and no new track does.
  const bool confirmed_seen = std::any_of(track_det.begin(), track_det.end(), [&](const auto& det) {
    return det && tracks_[static_cast<size_t>(&det - track_det.data())].hits >= config_.ball_confirm_hits;
  });
  const bool primary_stale =
      (!old_primary || t_s - tracks_[*old_primary].last_update_s > config_.ball_switch_s) && !confirmed_seen;
  std::optional<size_t> kicked_birth;
  for (size_t i : candidates) {
    if (det_used[i]) continue;
    Track tr;
    tr.kf = KalmanCv(t_s, balls[i].pos_m, config_.ball_meas_noise_m, config_.ball_accel_noise_mps2);
    tr.hits = 1;
    tr.last_update_s = t_s;
    tr.last_meas_m = balls[i].pos_m;
    tr.view_m = balls[i].pos_m;
    tr.id = next_id_++;
    // A ball appearing at a robot's front while the ball is lost (hidden by the robot, or gone from where it
    // was) is the ball leaving that robot: it is the ball at once, without waiting for confirmation.
    if (primary_stale && !kicked_birth) {
      for (const auto& r : robots) {
        const Vec2 rel = balls[i].pos_m - r.pos_m;
        if (rel.norm() > kFrontM) continue;
        if (r.oriented && rel.dot(Vec2(std::cos(r.orientation_rad), std::sin(r.orientation_rad))) <
                              std::cos(kFrontConeRad) * rel.norm()) {
          continue;
        }
        tr.kicked = true;
        kicked_birth = tracks_.size();
        break;
      }
    }
    tracks_.push_back(tr);
    track_det.push_back(i);
  }

  // The primary track: kept while alive and recent; otherwise a track born at a robot's front in this frame,
  // or the confirmed track updated most recently (ties: the one with more detections).
  std::optional<size_t> primary = old_primary;
  if (kicked_birth) {
    if (old_primary) before_kick_ = tracks_[*old_primary].id;
    primary = kicked_birth;
    primary_ = tracks_[*primary].id;
  } else if (primary && tracks_[*primary].kicked && tracks_[*primary].hits < config_.ball_confirm_hits &&
             !primary_updated) {
    // A track that took over from a robot's front but is not seen again while the old ball is: the old one
    // was the ball.
    const auto back = index_of(before_kick_);
    if (back && track_det[*back]) {
      primary = back;
      primary_ = tracks_[*back].id;
      before_kick_.reset();
    }
  }
  if (!primary || (!kicked_birth && t_s - tracks_[*primary].last_update_s > config_.ball_switch_s)) {
    for (size_t j = 0; j < tracks_.size(); ++j) {
      const Track& tr = tracks_[j];
      if (tr.hits < config_.ball_confirm_hits) continue;
      if (!primary || tr.last_update_s > tracks_[*primary].last_update_s ||
          (tr.last_update_s == tracks_[*primary].last_update_s && tr.hits > tracks_[*primary].hits)) {
        primary = j;
      }
    }
    if (primary) primary_ = tracks_[*primary].id;
  }
  std::optional<BallEstimate> out;
  if (primary && track_det[*primary] &&
      (tracks_[*primary].hits >= config_.ball_confirm_hits || tracks_[*primary].kicked)) {
    const Track& tr = tracks_[*primary];
    const BallDetection& det = balls[*track_det[*primary]];
    out = BallEstimate{t_s, tr.kf.pos_m(), tr.kf.vel_mps(), tr.last_meas_m, det.z_m, camera_id};
  }
  // Candidates that did not update the ball: false balls, second balls, candidates below the confidence.
  rejected_ += candidates.size() - (out ? 1 : 0);
  return out;
}

namespace {

/// Detections of one robot (or of the ball) less than this apart are one moment seen by two cameras, not motion: an SSL
/// camera sends at most 100 frames a second (10 ms apart; 13-17 ms at the usual 60-75 Hz), and a second
/// camera's view of a moment comes 0-5 ms after the first (the gaps between one robot's detections in the
/// RobôCIn recording peak at 2-3 ms, the second views, and at 14 ms, its cameras' frame period, with the fewest
/// at 5-7 ms; the simulator's cameras capture at the same instant). One camera never sends two frames this
/// close, so the rule needs no camera id and holds for sources that name none.
constexpr double kSecondViewS = 0.005;
/// ... and at most this far from the first view (two cameras' calibrations disagree by a few centimetres: 4.7 cm
/// for a robot at the field's edge at 1407.4 s of that recording); farther, it is another object.
constexpr double kSecondViewM = 0.1;
/// Two views of one moment farther apart than this differ by the cameras' calibration, not by noise: the
/// simulator's two views of one instant, with independent noise, lie up to 1.4 cm apart. Such an offset is kept for the
/// track, and a detection of that robot alone that lies at the offset from the prediction is the other camera's
/// view, moved back by it.
constexpr double kViewOffsetMinM = 0.02;
/// How long an offset between two cameras' views holds: calibration errors vary over metres of the field, which a
/// robot does not cross in half a second.
constexpr double kViewOffsetS = 0.5;

}  // namespace

BallTracker::View BallTracker::take_view(Track& tr, double t_s, const Vec2& pos_m) {
  const bool offset_held = tr.view_offset_s && t_s - *tr.view_offset_s <= kViewOffsetS;
  const bool calibrated = offset_held && tr.view_offset_hits >= 2;
  const double since_s = t_s - tr.last_update_s;
  if (tr.prior && since_s >= 0.0 && since_s < kSecondViewS && (pos_m - tr.view_m).norm() <= kSecondViewM) {
    // The two views of one moment, the first moved on by the ball's motion in between (a ball at 6 m/s moves
    // 2.4 cm in 4 ms): what is left is noise or the cameras' calibrations.
    const Vec2 d = pos_m - (tr.view_m + tr.prior->vel_mps() * since_s);
    // Independent noise (both views count) unless the difference lies nearer an offset the track holds.
    const bool near_held =
        offset_held && std::min((d - tr.view_offset_m).norm(), (d + tr.view_offset_m).norm()) < d.norm();
    if (!near_held && d.norm() < kViewOffsetMinM) return {pos_m, View::kNewMoment};
    // Which view is the followed camera's: the sign of the offset once known, else the view nearer the prediction.
    const bool other = offset_held ? (d - tr.view_offset_m).norm() <= (d + tr.view_offset_m).norm()
                                   : (pos_m - tr.prior->pos_at(t_s)).norm() >= (tr.view_m - tr.prior->pos_m()).norm();
    const Vec2 offset = other ? d : Vec2(-d);
    // One such moment may be a kick between the views (2 cm in 2.5 ms at 8 m/s); a calibration shows again.
    const bool again = offset_held && (offset - tr.view_offset_m).norm() < kViewOffsetMinM;
    tr.view_offset_hits = again ? tr.view_offset_hits + 1 : 1;
    tr.view_offset_m = again ? Vec2(0.5 * (tr.view_offset_m + offset)) : offset;
    tr.view_offset_s = t_s;
    if (tr.view_offset_hits < 2) return {pos_m, View::kNewMoment};
    return other ? View{pos_m - offset, View::kOtherAgain} : View{pos_m, View::kFollowedAgain};
  }
  if (calibrated) {
    const Vec2 innovation = pos_m - tr.kf.pos_m();
    if ((innovation - tr.view_offset_m).norm() < innovation.norm()) return {pos_m - tr.view_offset_m, View::kNewMoment};
  }
  return {pos_m, View::kNewMoment};
}

namespace {

/// The order of RobotTracker's tracks and of robots_at: by team, then id.
template <class A, class B>
bool before(const A& a, const B& b) {
  return a.team != b.team ? a.team < b.team : a.id < b.id;
}

}  // namespace

void RobotTracker::add_frame(double t_s, const std::vector<RobotDetection>& robots) {
  std::erase_if(tracks_, [&](const Track& tr) { return t_s - tr.last_update_s > config_.robot_timeout_s; });
  for (const auto& det : robots) {
    if (!det.id || det.team == TeamColor::kUnknown) continue;
    const struct {
      TeamColor team;
      uint32_t id;
    } key{det.team, *det.id};
    auto it = std::lower_bound(tracks_.begin(), tracks_.end(), key,
                               [](const Track& tr, const auto& k) { return before(tr, k); });
    if (it != tracks_.end() && it->team == det.team && it->id == *det.id) {
      Track& tr = *it;
      const double since_s = t_s - tr.last_update_s;
      if (since_s >= 0.0 && since_s < kSecondViewS && (det.pos_m - tr.view_m).norm() <= kSecondViewM) {
        // A second view of the moment of the last update: that update is made again, with the views' mean
        // where they agree within noise, else with the view nearer the prediction (the camera the track has
        // followed), keeping the other's offset from it. The offset between two calibrations is no motion.
        // (A track born at that moment has no prediction: it follows its first view.)
        const bool nearer = tr.prior && (det.pos_m - tr.prior->pos_m()).norm() < (tr.view_m - tr.prior->pos_m()).norm();
        const Vec2 ref = nearer ? det.pos_m : tr.view_m;
        const Vec2 other = nearer ? tr.view_m : det.pos_m;
        const bool offset = (other - ref).norm() >= kViewOffsetMinM;
        const Vec2 fused = offset ? ref : Vec2(0.5 * (ref + other));
        if (tr.prior) {
          tr.kf = *tr.prior;
          tr.kf.update(fused);
        } else {
          tr.kf = KalmanCv(tr.last_update_s, fused, config_.robot_meas_noise_m, config_.robot_accel_noise_mps2);
        }
        tr.view_m = ref;
        if (offset) {
          tr.view_offset_m = other - ref;
          tr.view_offset_s = tr.last_update_s;
        }
        continue;
      }
      tr.kf.predict(t_s);
      tr.prior = tr.kf;
      Vec2 pos_m = det.pos_m;
      const Vec2 innovation = det.pos_m - tr.kf.pos_m();
      if (tr.view_offset_s && t_s - *tr.view_offset_s <= kViewOffsetS &&
          (innovation - tr.view_offset_m).norm() < innovation.norm()) {
        pos_m -= tr.view_offset_m;  // the other camera alone, moved into the frame of the one followed
      }
      if ((pos_m - tr.kf.pos_m()).norm() > config_.robot_gate_m) {
        // A jump no robot can make: a misdetection or a robot put elsewhere; restart the track.
        tr.kf = KalmanCv(t_s, det.pos_m, config_.robot_meas_noise_m, config_.robot_accel_noise_mps2);
        tr.prior.reset();
        tr.view_offset_s.reset();
      } else {
        tr.kf.update(pos_m);
      }
      tr.view_m = det.pos_m;
      if (det.orientation_rad) {
        tr.orientation_rad =
            tr.oriented ? unwrap_angle(tr.orientation_rad, *det.orientation_rad) : *det.orientation_rad;
        tr.oriented = true;
      }
      tr.last_update_s = t_s;
      continue;
    }
    Track tr;
    tr.team = det.team;
    tr.id = *det.id;
    tr.kf = KalmanCv(t_s, det.pos_m, config_.robot_meas_noise_m, config_.robot_accel_noise_mps2);
    tr.orientation_rad = det.orientation_rad.value_or(0.0);
    tr.last_update_s = t_s;
    tr.oriented = det.orientation_rad.has_value();
    tr.view_m = det.pos_m;
    tracks_.insert(it, tr);
  }
}

std::vector<RobotEstimate> RobotTracker::robots_at(double t_s) const {
  std::vector<RobotEstimate> out;
  robots_at(t_s, out);
  return out;
}

void RobotTracker::robots_at(double t_s, std::vector<RobotEstimate>& out) const {
  out.clear();
  out.reserve(tracks_.size());
  for (const auto& tr : tracks_) {
    if (t_s - tr.last_update_s > config_.robot_timeout_s) continue;
    out.push_back(RobotEstimate{tr.team, tr.id, tr.last_update_s, tr.kf.pos_at(t_s), tr.kf.vel_mps(),
                                tr.orientation_rad, tr.oriented});
  }
}

}  // namespace kickscope::analysis
