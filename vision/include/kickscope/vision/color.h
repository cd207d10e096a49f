// Colours for the camera renderer and the HSV pipeline: 8-bit BGR, OpenCV HSV (hue 0..179), conversions and
// the parsers of the command line's colour arguments.
#pragma once

#include <cstdint>
#include <string_view>

#include "kickscope/core/result.h"

namespace kickscope::vision {

struct Bgr {
  uint8_t b = 0;
  uint8_t g = 0;
  uint8_t r = 0;
  bool operator==(const Bgr&) const = default;
};

/// OpenCV's 8-bit HSV: hue 0..179 (degrees / 2), saturation and value 0..255.
struct HsvColor {
  int h = 0;
  int s = 0;
  int v = 0;
  bool operator==(const HsvColor&) const = default;
};

/// Conversions with OpenCV's cvtColor (COLOR_HSV2BGR / COLOR_BGR2HSV), so that the renderer and the pipeline
/// agree exactly.
Bgr to_bgr(const HsvColor& hsv);
HsvColor to_hsv(const Bgr& bgr);

/// "H,S,V" with H in 0..179 and S, V in 0..255. Errors: "<what>: expected H,S,V (three integers), got '<text>'"
/// and "<what>: hue must be in 0..179, got <h>" (saturation/value: "in 0..255").
Result<HsvColor> parse_hsv(std::string_view text, std::string_view what);

/// A colour name (red, orange, yellow, green, cyan, blue, violet, magenta) or "H:S:V"; the named colours are
/// saturated and bright (violet is hue 147, the middle of the thesis's beacon range 144..150, eq. 3.5).
/// Error: "<what>: unknown colour '<text>' (red, orange, yellow, green, cyan, blue, violet, magenta or H:S:V)".
Result<HsvColor> parse_colour(std::string_view text, std::string_view what);

}  // namespace kickscope::vision
