// Bit-packed obstacle map filled and cleared from sonar cones (see obstacle_map.h).
#include "kickscope/firmware/rcj/obstacle_map.h"

#include <algorithm>
#include <bit>
#include <cmath>

namespace kickscope::firmware::rcj {

bool BitMatrix::read(int col, int row) const {
  if (col < 0 || col >= kCols || row < 0 || row >= kRows) return false;
  const size_t byte = static_cast<size_t>(row) * kBytesPerRow + static_cast<size_t>(col / 8);
  const auto mask = static_cast<uint8_t>(0x80u >> (col % 8));
  return (bytes_[byte] & mask) != 0;
}

void BitMatrix::write(int col, int row, bool value) {
  if (col < 0 || col >= kCols || row < 0 || row >= kRows) return;
  const size_t byte = static_cast<size_t>(row) * kBytesPerRow + static_cast<size_t>(col / 8);
  const auto mask = static_cast<uint8_t>(0x80u >> (col % 8));
  if (value) {
    bytes_[byte] = static_cast<uint8_t>(bytes_[byte] | mask);
  } else {
    bytes_[byte] = static_cast<uint8_t>(bytes_[byte] & ~mask);
  }
}

int BitMatrix::count() const {
  int n = 0;
  for (uint8_t b : bytes_) n += std::popcount(b);
  return n;
}

namespace {

constexpr float kCellsPerM = 100.0f;
constexpr float kColOffset = 0.5f * static_cast<float>(BitMatrix::kCols);  // 91 cells: y = 0 at col 91
constexpr float kRowOffset = 0.5f * static_cast<float>(BitMatrix::kRows);  // 121.5 cells: x = 0 mid row 121

Vec2f cell_centre(int col, int row) {
  return {(static_cast<float>(row) + 0.5f - kRowOffset) / kCellsPerM,
          (static_cast<float>(col) + 0.5f - kColOffset) / kCellsPerM};
}

}  // namespace

bool ObstacleMap::cell_of(const Vec2f& p_m, int* col, int* row) {
  const float c = std::floor(p_m.y() * kCellsPerM + kColOffset);
  const float r = std::floor(p_m.x() * kCellsPerM + kRowOffset);
  if (!(c >= 0.0f && c < static_cast<float>(BitMatrix::kCols) && r >= 0.0f &&
        r < static_cast<float>(BitMatrix::kRows))) {
    return false;
  }
  *col = static_cast<int>(c);
  *row = static_cast<int>(r);
  return true;
}

bool ObstacleMap::occupied(const Vec2f& p_m) const {
  int col = 0;
  int row = 0;
  return cell_of(p_m, &col, &row) && bits_.read(col, row);
}

void ObstacleMap::set(const Vec2f& p_m, bool value) {
  int col = 0;
  int row = 0;
  if (cell_of(p_m, &col, &row)) bits_.write(col, row, value);
}

void ObstacleMap::update_from_sonar(const Vec2f& sensor_m, float axis_rad, float cone_rad, float range_m) {
  const bool echo = range_m > 0.0f && range_m <= kSonarMaxRangeM;
  const float half = 0.5f * cone_rad;
  // Clear the cone up to just before the echo. The map is sparse: scan the bytes of the cone's bounding box,
  // skip empty ones, and test each set cell's centre against the cone exactly.
  const float clear_to = std::min(config_.max_clear_m, echo ? range_m - config_.clear_margin_m : config_.max_clear_m);
  if (clear_to > 0.0f) {
    const Vec2f axis(std::cos(axis_rad), std::sin(axis_rad));
    const float cos_half = std::cos(half);
    Vec2f lo = sensor_m;
    Vec2f hi = sensor_m;
    for (float a : {axis_rad - half, axis_rad, axis_rad + half}) {
      const Vec2f end = sensor_m + clear_to * Vec2f(std::cos(a), std::sin(a));
      lo = lo.cwiseMin(end);
      hi = hi.cwiseMax(end);
    }
    const int row0 = std::max(0, static_cast<int>(std::floor(lo.x() * kCellsPerM + kRowOffset)) - 1);
    const int row1 = std::min(BitMatrix::kRows - 1, static_cast<int>(std::floor(hi.x() * kCellsPerM + kRowOffset)) + 1);
    const int col0 = std::max(0, static_cast<int>(std::floor(lo.y() * kCellsPerM + kColOffset)) - 1);
    const int col1 = std::min(BitMatrix::kCols - 1, static_cast<int>(std::floor(hi.y() * kCellsPerM + kColOffset)) + 1);
    for (int row = row0; row <= row1; ++row) {
      for (int bc = col0 / 8; bc <= col1 / 8; ++bc) {
        const uint8_t b = bits_.byte(bc, row);
        if (b == 0) continue;
        for (int bit = 0; bit < 8; ++bit) {
          if ((b & (0x80u >> bit)) == 0) continue;
          const int col = 8 * bc + bit;
          const Vec2f rel = cell_centre(col, row) - sensor_m;
          const float dist = rel.norm();
          if (dist <= clear_to && rel.dot(axis) >= dist * cos_half) bits_.write(col, row, false);
        }
      }
    }
  }
  if (!echo || range_m > config_.max_mark_m) return;
  // An echo about as far as the nearest known surface in the cone is that surface.
  if (range_m >= expected_cone_range(field_, sensor_m, axis_rad, cone_rad) - config_.wall_margin_m) return;
  // Else something nearer is somewhere on the echo arc: mark the arc where it is not at a known wall.
  const int points = std::max(2, static_cast<int>(std::ceil(range_m * cone_rad * kCellsPerM)) + 1);
  for (int k = 0; k < points; ++k) {
    const float a = axis_rad - half + cone_rad * static_cast<float>(k) / static_cast<float>(points - 1);
    const Vec2f p = sensor_m + range_m * Vec2f(std::cos(a), std::sin(a));
    if (inside_field(field_, p, 0.0f) && distance_to_walls(field_, p) > config_.wall_margin_m) set(p, true);
  }
}

bool ObstacleMap::any_within(const Vec2f& centre_m, float radius_m) const {
  const int r_cells = static_cast<int>(std::ceil(radius_m * kCellsPerM));
  const int c0 = static_cast<int>(std::floor(centre_m.y() * kCellsPerM + kColOffset));
  const int r0 = static_cast<int>(std::floor(centre_m.x() * kCellsPerM + kRowOffset));
  const float r2 = radius_m * radius_m;
  for (int row = std::max(0, r0 - r_cells); row <= std::min(BitMatrix::kRows - 1, r0 + r_cells); ++row) {
    for (int col = std::max(0, c0 - r_cells); col <= std::min(BitMatrix::kCols - 1, c0 + r_cells); ++col) {
      if (bits_.read(col, row) && (cell_centre(col, row) - centre_m).squaredNorm() <= r2) return true;
    }
  }
  return false;
}

size_t ObstacleMap::collect(const Vec2f& centre_m, float radius_m, int stride_cm, std::span<Vec2f> out) const {
  const int s = std::max(1, stride_cm);
  const int r_cells = static_cast<int>(std::ceil(radius_m * kCellsPerM));
  const int c0 = static_cast<int>(std::floor(centre_m.y() * kCellsPerM + kColOffset));
  const int r0 = static_cast<int>(std::floor(centre_m.x() * kCellsPerM + kRowOffset));
  const float r2 = radius_m * radius_m;
  size_t n = 0;
  auto visit = [&](int col, int row) {
    if (n < out.size() && bits_.read(col, row)) {
      const Vec2f p = cell_centre(col, row);
      if ((p - centre_m).squaredNorm() <= r2) out[n++] = p;
    }
  };
  // Square rings of growing Chebyshev distance k (a multiple of the stride): nearest points come first.
  visit(c0, r0);
  for (int k = s; k <= r_cells && n < out.size(); k += s) {
    for (int d = -k; d <= k; d += s) {
      visit(c0 + d, r0 - k);
      visit(c0 + d, r0 + k);
    }
    for (int d = -k + s; d <= k - s; d += s) {
      visit(c0 - k, r0 + d);
      visit(c0 + k, r0 + d);
    }
  }
  return n;
}

}  // namespace kickscope::firmware::rcj
