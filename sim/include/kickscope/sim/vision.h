// Simulated SSL-Vision: a camera layout with overlap, noisy detection frames with missed detections and false
// ball candidates, and the geometry packet.
#pragma once

#include <vector>

#include "kickscope/core/units.h"
#include "kickscope/core/world.h"
#include "kickscope/sim/ball.h"
#include "kickscope/sim/random.h"

namespace kickscope::sim {

struct VisionNoise {
  double position_sigma_m = 0.003;
  double orientation_sigma_rad = deg_to_rad(2.0);
  double miss_rate = 0.03;        ///< per object and frame
  double false_ball_rate = 0.01;  ///< per camera frame: a low-confidence ball candidate
};

/// One camera: the rectangle of the field it sees (its quadrant/half plus the overlap) and its calibration.
struct Camera {
  uint32_t id = 0;
  Rect view_m;
  CameraCalibration calibration;
  double offset_s = 0.0;  ///< capture time offset from the common 60 Hz grid
  uint32_t frame_number = 0;
};

/// Division A: 4 cameras (quadrants), Division B: 2 (halves), each area grown by overlap_m / 2 across the
/// shared borders (so neighbouring cameras overlap by overlap_m). Cameras hang 4 m (B) / 6 m (A) above the
/// centre of their area; capture offsets 0, 1.3, 2.6, 3.9 ms.
std::vector<Camera> make_cameras(const FieldGeometry& field, double overlap_m);

/// A robot as vision sees it.
struct VisionRobot {
  TeamColor team = TeamColor::kUnknown;
  uint32_t id = 0;
  Vec2 pos_m = Vec2::Zero();
  double theta_rad = 0.0;
};

/// Where `camera` sees a ball at `pos_m` and height `z_m` above the ground: SSL-Vision reports no height, so it
/// places the ball where the camera's ray through the ball meets the ground, cam + (ball - cam) H / (H - z)
/// with the camera centre `cam` (its calibration's derived world position) at height H. A ball on the ground
/// (z 0) is seen where it is; an airborne one farther from the camera (two cameras see a chip at two places,
/// each moving away from its camera). Heights at or above the camera's are clamped just below it.
Vec2 seen_on_ground(const Camera& camera, const Vec2& pos_m, double z_m);

/// One detection frame of `camera` (its frame number is incremented) for the true state at capture time. The
/// ball is seen at `seen_on_ground` (also for the test whether it lies in the camera's view).
DetectionFrame detect(Camera& camera, double t_capture_s, double processing_s, const BallState& ball,
                      const std::vector<VisionRobot>& robots, const VisionNoise& noise, Rng& rng);

/// The geometry packet: field size, the standard SSL field lines and arcs (a RoboCupJunior field: its outer line,
/// penalty areas and centre circle, no halfway line and no chip model), the cameras and the ball model.
GeometryPacket geometry_packet(const FieldGeometry& field, const std::vector<Camera>& cameras, const BallParams& ball);

}  // namespace kickscope::sim
