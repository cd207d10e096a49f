// The latency search of velocity tracking: correlation_peak finds the lag the direct search over every lag finds
// (same lag, same correlations), on series with gaps, noise, edges and without variation.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include "kickscope/analyzer/velocity.h"
#include "kickscope/core/units.h"

namespace kickscope::analysis {
namespace {

// The definition: Pearson's r of ref[k] and meas[k + lag] over the k where both exist; a series whose variance is
// within 1e-9 of its mean square does not vary.
double pearson(const std::vector<double>& ref, const std::vector<double>& meas, long lag) {
  double sr = 0, sm = 0, srr = 0, smm = 0, srm = 0, c = 0;
  for (long k = 0; k < static_cast<long>(ref.size()); ++k) {
    const long j = k + lag;
    if (j < 0 || j >= static_cast<long>(meas.size())) continue;
    const double r = ref[static_cast<size_t>(k)], m = meas[static_cast<size_t>(j)];
    if (std::isnan(r) || std::isnan(m)) continue;
    sr += r, sm += m, srr += r * r, smm += m * m, srm += r * m, c += 1;
  }
  const double vr = srr - sr * sr / c, vm = smm - sm * sm / c;
  if (c < 3 || vr <= 1e-9 * srr || vm <= 1e-9 * smm) return kNaN;
  return (srm - sr * sm / c) / std::sqrt(vr * vm);
}

std::optional<LagPeak> direct_peak(const std::vector<double>& ref, const std::vector<double>& meas, long max_lag) {
  std::optional<LagPeak> best;
  for (long lag = -max_lag; lag <= max_lag; ++lag) {
    const double c = pearson(ref, meas, lag);
    if (!std::isnan(c) && (!best || c > best->at)) best = LagPeak{lag, c, kNaN, kNaN};
  }
  if (best && best->lag > -max_lag) best->before = pearson(ref, meas, best->lag - 1);
  if (best && best->lag < max_lag) best->after = pearson(ref, meas, best->lag + 1);
  return best;
}

// A command-like series: levels held for a while and ramps between them, with gaps; meas is ref delayed by
// `delay` steps, smoothed, with noise and gaps of its own.
struct Pair {
  std::vector<double> ref, meas;
};
Pair make_pair(std::mt19937& rng, size_t n, long delay, double noise) {
  std::uniform_real_distribution<double> level(-2.0, 2.0), u(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, noise);
  Pair p;
  p.ref.resize(n);
  double v = 0, target = level(rng);
  for (size_t k = 0; k < n; ++k) {
    if (u(rng) < 0.004) target = level(rng);
    v += std::clamp(target - v, -0.01, 0.01);
    p.ref[k] = v;
  }
  p.meas.assign(n, kNaN);
  double y = 0;
  for (size_t k = 0; k < n; ++k) {
    const long src = static_cast<long>(k) - delay;
    if (src < 0 || src >= static_cast<long>(n)) continue;
    y += 0.2 * (p.ref[static_cast<size_t>(src)] - y);
    p.meas[k] = y + gauss(rng);
  }
  for (auto* s : {&p.ref, &p.meas}) {
    for (int g = 0; g < 6; ++g) {
      const auto at = static_cast<size_t>(u(rng) * static_cast<double>(n));
      const auto len = static_cast<size_t>(u(rng) * 300);
      for (size_t k = at; k < std::min(n, at + len); ++k) (*s)[k] = kNaN;
    }
  }
  return p;
}

void expect_same(const std::optional<LagPeak>& got, const std::optional<LagPeak>& want) {
  ASSERT_EQ(got.has_value(), want.has_value());
  if (!want) return;
  EXPECT_EQ(got->lag, want->lag);
  EXPECT_NEAR(got->at, want->at, 1e-12);
  if (std::isnan(want->before))
    EXPECT_TRUE(std::isnan(got->before));
  else
    EXPECT_NEAR(got->before, want->before, 1e-12);
  if (std::isnan(want->after))
    EXPECT_TRUE(std::isnan(got->after));
  else
    EXPECT_NEAR(got->after, want->after, 1e-12);
}

TEST(latency_search_test, finds_the_direct_searchs_peak_on_noisy_series_with_gaps) {
  std::mt19937 rng(7);
  int checked = 0;
  // Lengths below one block, of a few blocks and not a multiple of a block; delays inside and at the range's ends.
  for (size_t n : {50, 700, 5000, 23457}) {
    for (long delay : {-160L, -37L, 0L, 12L, 159L, 160L}) {
      for (double noise : {0.0, 0.05, 0.5}) {
        const Pair p = make_pair(rng, n, delay, noise);
        const long max_lag = 160;
        SCOPED_TRACE(::testing::Message() << "n " << n << " delay " << delay << " noise " << noise);
        const auto want = direct_peak(p.ref, p.meas, max_lag);
        expect_same(correlation_peak(p.ref, p.meas, max_lag), want);
        if (want) ++checked;
      }
    }
  }
  EXPECT_GE(checked, 50);  // the shortest series (50 points, lags up to 160) mostly have none
}

TEST(latency_search_test, a_clean_delay_is_found_exactly) {
  std::mt19937 rng(3);
  const Pair p = make_pair(rng, 20000, 42, 0.0);
  const auto peak = correlation_peak(p.ref, p.meas, 160);
  ASSERT_TRUE(peak);
  // The smoothing of meas adds its own lag of a few steps to the 42.
  EXPECT_GE(peak->lag, 42);
  EXPECT_LE(peak->lag, 48);
  expect_same(peak, direct_peak(p.ref, p.meas, 160));
}

TEST(latency_search_test, small_lag_ranges_and_series_without_variation) {
  std::mt19937 rng(11);
  const Pair p = make_pair(rng, 3000, 2, 0.01);
  for (long max_lag : {0L, 1L, 5L})
    expect_same(correlation_peak(p.ref, p.meas, max_lag), direct_peak(p.ref, p.meas, max_lag));
  // A constant reference has no correlation at any lag; so has a series with fewer than 3 points in common.
  const std::vector<double> flat(3000, 0.7);
  EXPECT_FALSE(correlation_peak(flat, p.meas, 160));
  std::vector<double> sparse(3000, kNaN);
  sparse[10] = 1.0, sparse[20] = -1.0;
  EXPECT_FALSE(correlation_peak(sparse, p.meas, 5));
  // A constant stretch inside a varying series: only lags that overlap the variation count.
  std::vector<double> mostly_flat(3000, 0.3);
  for (size_t k = 1000; k < 1100; ++k) mostly_flat[k] = 0.3 + 0.01 * static_cast<double>(k - 1000);
  expect_same(correlation_peak(mostly_flat, p.meas, 160), direct_peak(mostly_flat, p.meas, 160));
}

}  // namespace
}  // namespace kickscope::analysis
