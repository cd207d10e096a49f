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

uint64_t rotl(uint64_t x, int k) {
  return (x << k) | (x >> (64 - k));
}

}  // namespace

Rng::Rng(uint64_t seed) {
  uint64_t x = seed;
  for (auto& s : s_) s = splitmix64(x);
}

uint64_t Rng::next_u64() {
  const uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double Rng::uniform() {
  return static_cast<double>(next_u64() >> 11) * 0x1.0p-53;
}

uint32_t Rng::below(uint32_t n) {
  // Lemire's multiply-shift; the tiny bias (< 2^-32) does not matter for a simulator.
  return static_cast<uint32_t>(((next_u64() >> 32) * static_cast<uint64_t>(n)) >> 32);
}

namespace {

// Ziggurat tables for the standard normal with 128 layers (Marsaglia and Tsang, "The Ziggurat Method for
// Generating Random Variables", J. Stat. Software 5(8), 2000): layer i spans x in [0, x_i] with equal areas
// v; k[i] is the acceptance threshold x_{i-1}/x_i scaled to 2^31, w[i] = x_i / 2^31, f[i] = exp(-x_i^2 / 2).
struct Ziggurat {
  static constexpr double kR = 3.442619855899;       // start of the tail
  static constexpr double kV = 9.91256303526217e-3;  // area of each layer
  std::array<uint32_t, 128> k{};
  std::array<double, 128> w{};
  std::array<double, 128> f{};
  Ziggurat() {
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
};

const Ziggurat& ziggurat() {
  static const Ziggurat z;
  return z;
}

}  // namespace

double Rng::normal(double mean, double sigma) {
  const Ziggurat& z = ziggurat();
  for (;;) {
    const uint64_t bits = next_u64();
    const size_t i = bits & 127u;
    const auto hz = static_cast<int32_t>(static_cast<uint32_t>(bits >> 32));
    const uint32_t mag = hz < 0 ? static_cast<uint32_t>(-static_cast<int64_t>(hz)) : static_cast<uint32_t>(hz);
    const double x = hz * z.w[i];
    if (mag < z.k[i]) return mean + sigma * x;  // inside the layer's rectangle: the common case
    if (i == 0) {
      // The tail beyond kR (Marsaglia 1964).
      double tx = 0.0;
      double ty = 0.0;
      do {
        tx = -std::log(1.0 - uniform()) / Ziggurat::kR;
        ty = -std::log(1.0 - uniform());
      } while (ty + ty < tx * tx);
      return mean + sigma * (hz > 0 ? Ziggurat::kR + tx : -Ziggurat::kR - tx);
    }
    if (z.f[i] + uniform() * (z.f[i - 1] - z.f[i]) < std::exp(-0.5 * x * x)) return mean + sigma * x;
  }
}

Rng Rng::split() {
  return Rng(next_u64() ^ 0x5deece66dULL);
}

}  // namespace kickscope::sim
