// A small seeded PRNG with its own uniform and normal distributions, identical on every platform and library.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace kickscope::sim {

namespace detail {

/// Ziggurat tables for the standard normal with 128 layers (Marsaglia and Tsang, "The Ziggurat Method for
/// Generating Random Variables", J. Stat. Software 5(8), 2000): layer i spans x in [0, x_i] with equal areas
/// v; k[i] is the acceptance threshold x_{i-1}/x_i scaled to 2^31, w[i] = x_i / 2^31, f[i] = exp(-x_i^2 / 2).
struct Ziggurat {
  static constexpr double kR = 3.442619855899;       // start of the tail
  static constexpr double kV = 9.91256303526217e-3;  // area of each layer
  std::array<uint32_t, 128> k{};
  std::array<double, 128> w{};
  std::array<double, 128> f{};
  Ziggurat();
};
extern const Ziggurat kZiggurat;

}  // namespace detail

/// xoshiro256** (Blackman and Vigna, 2018) seeded through splitmix64. The distributions are written here
/// because the std:: ones differ between standard library versions, which would break byte-identical output.
class Rng {
 public:
  explicit Rng(uint64_t seed);

  uint64_t next_u64() {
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
  /// Uniform in [0, 1) with 53 random bits.
  double uniform();
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n); n > 0.
  uint32_t below(uint32_t n);
  /// True with probability p.
  bool chance(double p) { return uniform() < p; }
  /// Normal(mean, sigma) by the ziggurat method (Marsaglia and Tsang 2000), tables built at first use.
  double normal(double mean, double sigma) {
    // The common case inline: the point falls inside its layer's rectangle (about 98.8 % of draws).
    const uint64_t bits = next_u64();
    const size_t i = bits & 127u;
    const auto hz = static_cast<int32_t>(static_cast<uint32_t>(bits >> 32));
    const uint32_t mag = hz < 0 ? static_cast<uint32_t>(-static_cast<int64_t>(hz)) : static_cast<uint32_t>(hz);
    if (mag < detail::kZiggurat.k[i]) return mean + sigma * (hz * detail::kZiggurat.w[i]);
    return normal_rejected(mean, sigma, i, hz);
  }
  /// A new generator whose stream is independent of this one (for sub-systems that must not shift each other).
  Rng split();

 private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  /// The rest of the ziggurat for a draw (layer i, signed 32 bits hz) outside its layer's rectangle.
  double normal_rejected(double mean, double sigma, size_t i, int32_t hz);

  uint64_t s_[4];
};

}  // namespace kickscope::sim
