// xoshiro256** generator and the uniform/normal distributions of the simulator.
#include "kickscope/sim/random.h"

#include <array>
#include <cmath>

namespace kickscope::sim {

namespace {

uint64_t splitmix64(uint64_t& x) {
  uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace

Rng::Rng(uint64_t seed) {
  uint64_t x = seed;
  for (auto& s : s_) s = splitmix64(x);
}

double Rng::uniform() {
  return static_cast<double>(next_u64() >> 11) * 0x1.0p-53;
}

uint32_t Rng::below(uint32_t n) {
  // Lemire's multiply-shift; the tiny bias (< 2^-32) does not matter for a simulator.
  return static_cast<uint32_t>(((next_u64() >> 32) * static_cast<uint64_t>(n)) >> 32);
}

namespace detail {

Ziggurat::Ziggurat() {
  constexpr double m = 2147483648.0;  // 2^31
  double dn = kR;
  double tn = dn;
  const double q = kV / std::exp(-0.5 * dn * dn);
  k[0] = static_cast<uint32_t>((dn / q) * m);
  k[1] = 0;
  w[0] = q / m;
  w[127] = dn / m;
  f[0] = 1.0;
  f[127] = std::exp(-0.5 * dn * dn);
  for (int i = 126; i >= 1; --i) {
    dn = std::sqrt(-2.0 * std::log(kV / dn + std::exp(-0.5 * dn * dn)));
    k[i + 1] = static_cast<uint32_t>((dn / tn) * m);
    tn = dn;
    f[i] = std::exp(-0.5 * dn * dn);
    w[i] = dn / m;
  }
}

const Ziggurat kZiggurat;

}  // namespace detail

double Rng::normal_rejected(double mean, double sigma, size_t i, int32_t hz) {
  const detail::Ziggurat& z = detail::kZiggurat;
  for (;;) {
    const double x = hz * z.w[i];
    if (i == 0) {
      // The tail beyond kR (Marsaglia 1964).
      double tx = 0.0;
      double ty = 0.0;
      do {
        tx = -std::log(1.0 - uniform()) / detail::Ziggurat::kR;
        ty = -std::log(1.0 - uniform());
      } while (ty + ty < tx * tx);
      return mean + sigma * (hz > 0 ? detail::Ziggurat::kR + tx : -detail::Ziggurat::kR - tx);
    }
    if (z.f[i] + uniform() * (z.f[i - 1] - z.f[i]) < std::exp(-0.5 * x * x)) return mean + sigma * x;
    // A new draw; the rectangle test first, as in normal().
    const uint64_t bits = next_u64();
    i = bits & 127u;
    hz = static_cast<int32_t>(static_cast<uint32_t>(bits >> 32));
    const uint32_t mag = hz < 0 ? static_cast<uint32_t>(-static_cast<int64_t>(hz)) : static_cast<uint32_t>(hz);
    if (mag < z.k[i]) return mean + sigma * (hz * z.w[i]);
  }
}

Rng Rng::split() {
  return Rng(next_u64() ^ 0x5deece66dULL);
}

}  // namespace kickscope::sim
