#pragma once
// Portable seeded draws on std::mt19937_64 (the standard library's
// distributions differ between implementations; these do not).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

namespace zoo::data::synthetic {

// splitmix64 of seed + stream: independent engines for independent purposes.
inline std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Standard normal by Box-Muller (one value per call).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  // Normal clipped to mean +- 2 sd.
  double clipped_normal(double mean, double sd) {
    return std::clamp(mean + sd * normal(), mean - 2.0 * sd, mean + 2.0 * sd);
  }
  // Exponential waiting time for a Poisson process of `rate` per second.
  double exponential(double rate) { return -std::log(1.0 - uniform()) / rate; }

 private:
  std::mt19937_64 engine_;
};

}  // namespace zoo::data::synthetic
