// The pixel frame of the report's field maps: where a field position (SSL frame, metres) lands in the image.
#pragma once

#include "kickscope/core/field.h"

namespace kickscope::reports {

/// Width of every field map, pixels.
inline constexpr int kFieldMapWidthPx = 1600;
/// Title band above the field and legend band below it, pixels.
inline constexpr int kTitleBandPx = 96;
inline constexpr int kLegendBandPx = 120;
/// Gap between the image border and the boundary wall, pixels.
inline constexpr int kFieldMarginPx = 24;

struct Pixel {
  int x = 0;  ///< column, from the left
  int y = 0;  ///< row, from the top
  bool operator==(const Pixel&) const = default;
};

/// The whole area inside the boundary walls drawn to scale, +x to the right, +y up, centre spot in the middle of
/// the field band.
struct FieldView {
  FieldGeometry field;
  int width_px = kFieldMapWidthPx;
  int height_px = 0;
  double px_per_m = 0.0;
  double center_x_px = 0.0;  ///< column of the centre spot (fractional)
  double center_y_px = 0.0;  ///< row of the centre spot (fractional)

  /// Nearest pixel of a field position.
  Pixel to_px(const Vec2& pos_m) const;
  /// A length in metres as pixels, rounded, at least 1.
  int len_px(double length_m) const;
};

/// The view of `field` at `width_px` with the title and legend bands.
FieldView make_field_view(const FieldGeometry& field, int width_px = kFieldMapWidthPx);

}  // namespace kickscope::reports
