// The linearly interpolated quantile of a sample, shared by the analyzer's bootstrap spreads.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace kickscope::analysis {

/// The q-quantile (0 <= q <= 1) of v, interpolated between neighbouring order statistics; v must not be empty.
inline double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace kickscope::analysis
