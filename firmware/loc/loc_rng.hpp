#pragma once
// The particle filter's own random numbers: an integer generator and arithmetic-only transforms,
// so the native and the aarch64 builds draw the same bits (no std:: distributions, no libm).
#include <cstdint>

namespace harmoni::loc {

// xoshiro256** (Blackman and Vigna, 2018), seeded through splitmix64 as its authors recommend.
class LocRng {
 public:
  explicit LocRng(std::uint64_t seed = 1) { reseed(seed); }

  void reseed(std::uint64_t seed) {
    std::uint64_t x = seed;
    for (std::uint64_t& w : s_) {
      x += 0x9E3779B97F4A7C15ull;
      std::uint64_t z = x;
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
      w = z ^ (z >> 31);
    }
  }

  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  // Uniform in [0, 1): the top 53 bits, exactly representable.
  double uniform01() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }

  // A zero-mean normal sample of standard deviation sigma: Probabilistic Robotics Table 5.4,
  // sample_normal_distribution(b) = 1/2 sum_{i=1..12} rand(-b, b) with b = sigma (variance of
  // the sum: 12 * (2b)^2 / 12 / 4 = b^2). Additions only: bit-identical on every target.
  double gaussian(double sigma) {
    if (!(sigma > 0.0)) return 0.0;
    double sum = 0.0;
    for (int i = 0; i < 12; ++i) sum += uniform(-sigma, sigma);
    return 0.5 * sum;
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4]{};
};

}  // namespace harmoni::loc
