// Core world types: raw camera detections, geometry packets and tracked frames, all in SI units.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "kickscope/core/field.h"

namespace kickscope {

/// Team colour, numbered as the SSL game controller's Team enum (1 = yellow, 2 = blue).
enum class TeamColor : uint8_t { kUnknown = 0, kYellow = 1, kBlue = 2 };

std::string_view to_string(TeamColor team);
inline TeamColor other(TeamColor t) {
  return t == TeamColor::kYellow ? TeamColor::kBlue : t == TeamColor::kBlue ? TeamColor::kYellow : t;
}

/// One ball candidate seen by one camera.
struct BallDetection {
  double confidence = 0.0;  ///< 0..1
  Vec2 pos_m = Vec2::Zero();
  std::optional<double> z_m;  ///< height, simulators only
  std::optional<uint32_t> area_px;
  Vec2 pixel = Vec2::Zero();
  bool operator==(const BallDetection&) const = default;
};

/// One robot seen by one camera.
struct RobotDetection {
  TeamColor team = TeamColor::kUnknown;
  std::optional<uint32_t> id;
  double confidence = 0.0;
  Vec2 pos_m = Vec2::Zero();
  std::optional<double> orientation_rad;
  std::optional<double> height_m;
  Vec2 pixel = Vec2::Zero();
  bool operator==(const RobotDetection&) const = default;
};

/// What one camera reported for one captured image. Times are the sender's Unix seconds.
struct DetectionFrame {
  uint32_t camera_id = 0;
  uint32_t frame_number = 0;
  double t_capture_s = 0.0;
  double t_sent_s = 0.0;
  std::optional<double> t_capture_camera_s;  ///< camera clock, not necessarily Unix
  std::vector<BallDetection> balls;
  std::vector<RobotDetection> robots;  ///< both teams; yellow before blue as on the wire
  bool operator==(const DetectionFrame&) const = default;
};

/// A field line or arc from a geometry packet (metres, radians).
struct FieldLine {
  std::string name;
  Vec2 p1_m = Vec2::Zero();
  Vec2 p2_m = Vec2::Zero();
  double thickness_m = 0.0;
  std::optional<int> shape_type;
  bool operator==(const FieldLine&) const = default;
};

struct FieldArc {
  std::string name;
  Vec2 center_m = Vec2::Zero();
  double radius_m = 0.0;
  double a1_rad = 0.0;
  double a2_rad = 0.0;
  double thickness_m = 0.0;
  std::optional<int> shape_type;
  bool operator==(const FieldArc&) const = default;
};

/// Camera calibration as ssl-vision sends it; translations in metres, intrinsics in pixels.
struct CameraCalibration {
  uint32_t camera_id = 0;
  double focal_length = 0.0;
  double principal_point_x = 0.0;
  double principal_point_y = 0.0;
  double distortion = 0.0;
  double q0 = 0.0, q1 = 0.0, q2 = 0.0, q3 = 0.0;
  Vec3 t_m = Vec3::Zero();
  std::optional<Vec3> derived_camera_world_t_m;
  std::optional<uint32_t> pixel_image_width;
  std::optional<uint32_t> pixel_image_height;
  bool operator==(const CameraCalibration&) const = default;
};

/// The two-phase straight ball model (accelerations negative, m/s^2) and the chip model.
struct BallModel {
  double acc_slide_mps2 = -3.0;
  double acc_roll_mps2 = -0.26;
  double k_switch = 0.7;  ///< the ball starts rolling at k_switch times its initial speed
  bool operator==(const BallModel&) const = default;
};

/// Distance (m) a ball rolls from `v0_mps` until it stops under the two-phase straight `model`.
double rolling_distance_m(double v0_mps, const BallModel& model);
/// The ball's speed (m/s) after rolling `s_m` from `v0_mps` under the two-phase straight `model` (0 once it
/// stopped before).
double speed_after_m(double v0_mps, double s_m, const BallModel& model);

struct ChipModel {
  double damping_xy_first_hop = 0.0;
  double damping_xy_other_hops = 0.0;
  double damping_z = 0.0;
  bool operator==(const ChipModel&) const = default;
};

/// A geometry packet (current or 2010-legacy layout), converted to metres.
struct GeometryPacket {
  FieldGeometry field;
  bool legacy = false;  ///< came from a type-2 (2010-2014) packet
  std::vector<FieldLine> lines;
  std::vector<FieldArc> arcs;
  std::vector<CameraCalibration> calibrations;
  std::optional<BallModel> ball_model;
  std::optional<ChipModel> chip_model;
};

/// A vision wrapper packet: a detection frame, a geometry packet, or both.
struct VisionPacket {
  std::optional<DetectionFrame> detection;
  std::optional<GeometryPacket> geometry;
  std::optional<int> source;  ///< SSL_Source enum value
};

/// One tracked ball (tracker packets use metres and m/s; z is the height).
struct TrackedBall {
  Vec3 pos_m = Vec3::Zero();
  std::optional<Vec3> vel_mps;
  std::optional<double> visibility;
  bool operator==(const TrackedBall&) const = default;
};

struct TrackedRobot {
  TeamColor team = TeamColor::kUnknown;
  uint32_t id = 0;
  Vec2 pos_m = Vec2::Zero();
  double orientation_rad = 0.0;
  std::optional<Vec2> vel_mps;
  std::optional<double> vel_angular_radps;
  std::optional<double> visibility;
  bool operator==(const TrackedRobot&) const = default;
};

struct KickedBall {
  Vec2 pos_m = Vec2::Zero();
  Vec3 vel_mps = Vec3::Zero();
  double start_t_s = 0.0;
  std::optional<double> stop_t_s;
  std::optional<Vec2> stop_pos_m;
  std::optional<TeamColor> robot_team;
  std::optional<uint32_t> robot_id;
  bool operator==(const KickedBall&) const = default;
};

/// A tracked frame: one estimate of the whole world at `t_s` (Unix seconds).
struct TrackedFrame {
  std::string uuid;
  std::optional<std::string> source_name;
  uint32_t frame_number = 0;
  double t_s = 0.0;
  std::vector<TrackedBall> balls;  ///< first = primary
  std::vector<TrackedRobot> robots;
  std::optional<KickedBall> kicked_ball;
  std::vector<int> capabilities;
  bool operator==(const TrackedFrame&) const = default;
};

}  // namespace kickscope
