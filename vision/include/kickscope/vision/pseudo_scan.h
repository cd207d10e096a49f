// A pseudo laser scan: ranges to the field's wall along bearings in the robot frame, as made from a local
// camera image (KIKS 2024 TDP, section 3.2) or from the simulator's truth, and consumed by the localisers.
#pragma once

#include <vector>

namespace kickscope::vision {

/// One ray of a scan. `bearing_rad`: in the robot frame, CCW from the robot's forward axis. `range_m`: from the
/// robot's centre to the wall along the ray on the floor plane; <= 0 means no return on this ray.
struct ScanRay {
  double bearing_rad = 0.0;
  double range_m = 0.0;
};

struct PseudoScan {
  double t_s = 0.0;
  double max_range_m = 0.0;  ///< returns beyond this are not reported (ray gets range 0)
  std::vector<ScanRay> rays;
};

}  // namespace kickscope::vision
