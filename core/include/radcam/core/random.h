#pragma once

#include <cstdint>
#include <random>

namespace radcam {

// A seeded random source whose sequence is the same on every platform and standard library:
// std::mt19937_64's output is fixed by the standard, but std::*_distribution are not, so the
// transforms to uniform and normal variates are our own.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  // An independent seed for a sub-stream (an episode, a frame, a worker), so that the draws of
  // one part do not depend on how many draws another part made.
  static std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t stream);

  std::uint64_t NextU64() { return engine_(); }
  // Uniform on [0, 1), 53 random bits.
  double Uniform01();
  // Uniform on [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform01(); }
  // Normal with the given mean and standard deviation (Marsaglia's polar method).
  double Normal(double mean, double stddev);

 private:
  std::mt19937_64 engine_;
  bool has_spare_normal_ = false;
  double spare_normal_ = 0.0;
};

}  // namespace radcam
