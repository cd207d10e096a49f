// A small seeded PRNG with its own uniform and normal distributions, identical on every platform and library.
#pragma once

#include <cstdint>

namespace kickscope::sim {

/// xoshiro256** (Blackman and Vigna, 2018) seeded through splitmix64. The distributions are written here
/// because the std:: ones differ between standard library versions, which would break byte-identical output.
class Rng {
 public:
  explicit Rng(uint64_t seed);

  uint64_t next_u64();
  /// Uniform in [0, 1) with 53 random bits.
  double uniform();
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n); n > 0.
  uint32_t below(uint32_t n);
  /// True with probability p.
  bool chance(double p) { return uniform() < p; }
  /// Normal(mean, sigma) by the ziggurat method (Marsaglia and Tsang 2000), tables built at first use.
  double normal(double mean, double sigma);
  /// A new generator whose stream is independent of this one (for sub-systems that must not shift each other).
  Rng split();

 private:
  uint64_t s_[4];
};

}  // namespace kickscope::sim
