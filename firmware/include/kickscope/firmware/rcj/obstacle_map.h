// The obstacle map (docs/sources.md, "Matrix of obstacles"): one bit per square centimetre of the 182 x 243 cm
// field inside the walls, set where a sonar cone's echo is not explained by the known walls and cleared along
// the cone when the echo comes from farther away.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "kickscope/firmware/rcj/field_model.h"
#include "kickscope/firmware/rcj/robot_io.h"

namespace kickscope::firmware::rcj {

/// A bit-packed boolean matrix as the seed's BitMatrix: `kCols` columns of 8 per byte, most significant bit
/// first, `kRows` rows. Out-of-range reads are false and out-of-range writes are ignored.
class BitMatrix {
 public:
  static constexpr int kCols = 182;  ///< across the field (y), 1 cm each
  static constexpr int kRows = 243;  ///< along the field (x), 1 cm each
  static constexpr int kBytesPerRow = (kCols + 7) / 8;
  static constexpr size_t kBytes = static_cast<size_t>(kBytesPerRow) * kRows;  ///< 5589

  bool read(int col, int row) const;
  void write(int col, int row, bool value);
  void clear() { bytes_.fill(0); }
  /// Number of set bits.
  int count() const;
  /// The byte holding columns 8 * byte_col .. 8 * byte_col + 7 of `row` (most significant bit first); 0 when
  /// out of range.
  uint8_t byte(int byte_col, int row) const {
    if (byte_col < 0 || byte_col >= kBytesPerRow || row < 0 || row >= kRows) return 0;
    return bytes_[static_cast<size_t>(row) * kBytesPerRow + static_cast<size_t>(byte_col)];
  }

 private:
  std::array<uint8_t, kBytes> bytes_{};
};

struct ObstacleMapConfig {
  float wall_margin_m = 0.06f;   ///< echoes this close to a known wall are the wall, not an obstacle
  float clear_margin_m = 0.04f;  ///< cells this close before the echo are not cleared
  float max_clear_m = 1.5f;      ///< no echo: the cone is cleared to this range only (far readings are noise)
  float max_mark_m = 1.2f;       ///< echoes farther than this are not marked (too wide an arc)
};

/// Field coordinates on the BitMatrix: cell (col, row) covers y in [col - 91, col - 90) cm, x in
/// [row - 121.5, row - 120.5) cm.
class ObstacleMap {
 public:
  ObstacleMap(const FieldModel& field = {}, const ObstacleMapConfig& config = {}) : field_(field), config_(config) {}

  void clear() { bits_.clear(); }
  bool occupied(const Vec2f& p_m) const;
  void set(const Vec2f& p_m, bool value);
  int count() const { return bits_.count(); }
  const BitMatrix& bits() const { return bits_; }

  /// One sonar reading: `sensor_m` the sonar's position on the mount circle, `axis_rad` its field direction,
  /// `cone_rad` the full cone, `range_m` <= 0 for no echo. Clears every set cell whose centre lies in the cone
  /// before the echo (or up to max_clear_m without one); then, when the echo (within max_mark_m) is nearer than
  /// the known walls and posts in the cone (expected_cone_range), marks the echo arc except where it touches
  /// a known wall.
  void update_from_sonar(const Vec2f& sensor_m, float axis_rad, float cone_rad, float range_m);

  /// True when any set cell lies within `radius_m` of `centre_m`.
  bool any_within(const Vec2f& centre_m, float radius_m) const;
  /// Set cells within `radius_m` of `centre_m`, sampled every `stride_cm` cells (>= 1), as cell centres,
  /// nearest rows first; returns how many were written (at most out.size()).
  size_t collect(const Vec2f& centre_m, float radius_m, int stride_cm, std::span<Vec2f> out) const;

 private:
  static bool cell_of(const Vec2f& p_m, int* col, int* row);

  FieldModel field_;
  ObstacleMapConfig config_;
  BitMatrix bits_;
};

}  // namespace kickscope::firmware::rcj
