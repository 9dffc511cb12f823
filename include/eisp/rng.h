// Seeded random draws. std::mt19937_64's output is fixed by the C++ standard; the distributions
// here are written out so that the same seed gives the same numbers on every standard library.
#pragma once

#include <cstdint>
#include <random>

namespace eisp {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  // Uniform on [0, 1).
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Uniform integer on [0, n).
  std::uint64_t below(std::uint64_t n);
  // Geometric(p) on {0, 1, 2, ...}: P(k) = p (1 - p)^k (SPEC §6), stopped early at `cap`
  // (returns cap for every k >= cap).
  int geometric(double p, int cap = 1 << 30);

 private:
  std::mt19937_64 engine_;
};

// Seed of the i-th independent stream derived from a user seed (splitmix64 of both).
std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream);

}  // namespace eisp
