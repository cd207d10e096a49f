// The linearly interpolated quantile of a sample and the bootstrap spread built on it, shared by the analyzer's fits.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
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

/// The interquartile range of `statistic` over `rounds` resamples (with replacement) of `keep` items: statistic is
/// called with a function that maps k < keep to the k-th drawn item in [0, keep). The draws come from a fixed
/// linear congruential sequence, so the figures repeat from run to run. 0 when rounds <= 0.
template <class Statistic>
double bootstrap_iqr(int rounds, size_t keep, Statistic statistic) {
  std::vector<double> resampled;
  uint64_t state = 0x9E3779B97F4A7C15ULL;
  std::vector<size_t> pick(keep);
  for (int b = 0; b < rounds; ++b) {
    for (size_t& k : pick) {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      k = static_cast<size_t>((state >> 33) % keep);
    }
    resampled.push_back(statistic([&](size_t k) { return pick[k]; }));
  }
  return resampled.empty() ? 0.0 : quantile(resampled, 0.75) - quantile(resampled, 0.25);
}

}  // namespace kickscope::analysis
