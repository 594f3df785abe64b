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

/// The streams derived from planner.seed (and a sweep's seed), named: each consumer of
/// random numbers has its own, so that adding draws to one never moves another's.
namespace seed_stream {
/// ELMO's Monte-Carlo starts at support point k.
inline std::uint64_t support_point(std::size_t k) { return k; }
/// ELMO at the n-th inserted support point (above every given point's index).
inline std::uint64_t inserted_point(int n) { return 1000000u + static_cast<std::uint64_t>(n); }
/// OMPL's proposal i ≥ 1 for blocked stretch k (proposal 0 takes planner.seed itself).
inline std::uint64_t proposal(std::size_t k, int i) { return 0x50520000u + 1024u * k + static_cast<unsigned>(i); }
/// The collision scene's random configurations for always/never-touching pairs.
inline constexpr std::uint64_t kPairSampling = 0xC0111DE;
/// The digital shift of a sweep's Sobol points.
inline constexpr std::uint64_t kSobolShift = 0x50b01;
/// A sweep's Latin hypercube, dimension d.
inline std::uint64_t hypercube_dimension(int d) { return static_cast<std::uint64_t>(d); }
/// Fixed seeds of the loader's self-checks (not planner.seed: a cell's checks must not
/// depend on the seed it plans with): the compiled kinematics against the generic code,
/// and OPW's parameters derived from the URDF.
inline constexpr std::uint64_t kGeneratedKinematicsCheck = 12345;
/// The analytic solvers' parameters against the URDF's forward kinematics.
inline constexpr std::uint64_t kOpwParameterCheck = 4242, kUrParameterCheck = 4243;
inline constexpr std::uint64_t kOpwDerivation = 9173, kUrDerivation = 9174;
}  // namespace seed_stream

}  // namespace cellplan
