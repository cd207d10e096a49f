// The RoboCupJunior robot's sensors as functions of the true world plus seeded noise: 12 ultrasonic cones with
// lost echoes and crosstalk, a compass pulled by the motors, a Pixy-like camera on a rate-limited tilt servo,
// three line modules and the ball-possession sensor.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "kickscope/core/field.h"
#include "kickscope/core/units.h"
#include "kickscope/firmware/rcj/robot_io.h"
#include "kickscope/sim/random.h"
#include "kickscope/sim/rcj_world.h"

namespace kickscope::sim {

/// Noise and timing of the simulated sensors (defaults: URM37-class sonars, a CMPS11-class compass near
/// motors, a Pixy CMUcam5 at 50 frames/s; the RoboCupJunior robot (docs/sources.md) names the parts, the figures
/// are typical values).
struct RcjSensorNoise {
  double sonar_period_s = 0.05;  ///< all 12 sonars fire together, a new set of readings every period
  double sonar_sigma_m = 0.005;  ///< range noise: sigma = sonar_sigma_m + sonar_sigma_rel * range
  double sonar_sigma_rel = 0.01;
  double sonar_loss_rate = 0.02;  ///< a reading with no echo (reported as 0)
  /// Crosstalk: per neighbour (up to two sensors on each side) whose echo came back earlier, the probability that
  /// this sensor takes the neighbour's echo instead of its own (so it grows with the sensors firing together).
  double sonar_crosstalk_rate = 0.01;
  double compass_sigma_rad = deg_to_rad(1.0);
  double compass_bias_rad_per_duty = deg_to_rad(1.5);  ///< bias per unit of summed |motor duty| (max 4)
  double camera_sigma_px = 1.0;                        ///< blob centre noise
  double camera_size_sigma_px = 0.5;                   ///< blob width / height noise
  double camera_miss_rate = 0.03;
  double camera_min_blob_px = 2.0;  ///< smaller blobs are not reported
  double servo_rate_radps = 10.47;  ///< 9 g servo: 60 degrees in 0.1 s
};

/// A straight obstacle face for the sonars.
struct SonarSegment {
  Vec2 a_m;
  Vec2 b_m;
};
/// A round obstacle (another robot).
struct SonarCircle {
  Vec2 center_m;
  double radius_m = 0.0;
};

/// The wall faces the sonars see: the four boundary walls and the outline of every goal wall (thick segments as
/// rectangles).
std::vector<SonarSegment> rcj_sonar_faces(const std::vector<WallSegment>& walls);

/// Distance from `origin_m` to the nearest obstacle point inside the cone around `axis_rad` (full angle
/// `cone_rad`), exact for segments and circles; nullopt when nothing lies within max_range_m.
std::optional<double> sonar_cone_range(const Vec2& origin_m, double axis_rad, double cone_rad,
                                       const std::vector<SonarSegment>& faces, const std::vector<SonarCircle>& circles,
                                       double max_range_m);

/// Noise-free ranges of robot `i`'s 12 sonars (from the mount circle; nullopt: no echo within range).
std::array<std::optional<double>, rcj::kSonarCount> true_sonar_ranges(const RcjWorld& world, size_t i,
                                                                      const std::vector<SonarSegment>& faces);

/// The compass: heading + bias (compass_bias_rad_per_duty * sum |duty|) + noise, wrapped to [-pi, pi).
double compass_reading(double theta_rad, const std::array<float, rcj::kMotorCount>& duty, const RcjSensorNoise& noise,
                       Rng& rng);

/// A ball blob in pixels (origin top-left, y down).
struct Blob {
  double x_px = 0.0;
  double y_px = 0.0;
  double width_px = 0.0;
  double height_px = 0.0;
};

/// Pinhole projection of a ball of `ball_radius_m` whose centre is at `ball_local_m` (robot frame, x forward,
/// y left) on the floor, seen by `camera` at tilt `tilt_rad`: centre pixel from the ray to the ball centre,
/// width = 2 r fx / depth, height = 2 r fy / depth (fx = (W/2) / tan(hfov/2), same for y). nullopt when the centre
/// falls outside the image or the ball is behind the camera.
std::optional<Blob> project_ball(const rcj::CameraModel& camera, double tilt_rad, const Vec2& ball_local_m,
                                 double ball_radius_m);

/// Whether the field point lies on a white line: the outer line (the playing-area edge, line inside it) or
/// a penalty-area line (front and sides of the 0.25 x 0.80 m rectangle; rounded corners not modelled).
bool on_white_line(const FieldGeometry& field, const Vec2& p_m);

/// Line module positions in the robot frame: front, left, right (robot_io.h order).
std::array<Vec2, rcj::kLineSensorCount> line_sensor_positions(const rcj::RobotGeometry& geometry);

/// One robot's sensor hardware: the servo's position, the held sonar readings and its own noise stream.
class RcjSensorModel {
 public:
  RcjSensorModel(const RcjSensorNoise& noise, uint64_t seed) : noise_(noise), rng_(seed) {}

  /// Reads robot `i` at time t_s (`dt_s` since the previous read; the servo moves towards the last
  /// camera_tilt_cmd_rad meanwhile). The radio bytes are filled by the caller.
  rcj::Sensors read(const RcjWorld& world, size_t i, const std::vector<SonarSegment>& faces, double t_s, double dt_s);

  double tilt_rad() const { return tilt_rad_; }

 private:
  RcjSensorNoise noise_;
  Rng rng_;
  double tilt_rad_ = 0.0;
  double next_sonar_s_ = 0.0;
  std::array<float, rcj::kSonarCount> sonar_m_{};
};

}  // namespace kickscope::sim
