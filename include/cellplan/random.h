// Seeded randomness that gives the same numbers on every platform: std::mt19937_64
// is specified bit for bit, the standard distributions are not, so uniform()
// builds doubles from the raw 53 high bits itself.
#pragma once

#include <cstdint>
#include <random>

namespace cellplan {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  std::uint64_t next() { return engine_(); }

 private:
  std::mt19937_64 engine_;
};

/// A seed for stream `index` derived from a base seed (SplitMix64 finaliser), so
/// that each support point has its own reproducible stream whatever the order of
/// evaluation.
inline std::uint64_t derive_seed(std::uint64_t base, std::uint64_t index) {
  std::uint64_t z = base + 0x9E3779B97F4A7C15ull * (index + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace cellplan
