#pragma once
// Seeded random numbers with results fixed by this code alone (not by the standard
// library's distributions, which differ between implementations), and stable seed
// derivation so that adding an object to a model does not change another object's draws.

#include <cstdint>
#include <span>
#include <string_view>

namespace nefsim {

/// xoshiro256** seeded through SplitMix64.
class Rng {
 public:
  explicit Rng(std::uint64_t seed);

  std::uint64_t next_u64();
  /// Uniform on [0, 1) with 53 random bits.
  double uniform();
  /// Uniform on [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal by the Box–Muller transform (one draw per call, no cached pair).
  double normal();
  /// Fills `out` with standard normals by Marsaglia's polar method, two from each accepted
  /// pair of uniforms (one logarithm and one square root a pair, no trigonometry): about three
  /// times the rate of normal(), for a process that draws a vector every step. Its values are
  /// not normal()'s.
  void normals(std::span<double> out);
  /// Uniform integer on [0, n); n > 0.
  std::uint64_t below(std::uint64_t n);

 private:
  std::uint64_t s_[4];
};

/// A child seed from a parent seed and a key (e.g. "ensemble/a/encoders"); a pure function
/// of both, so each object's stream depends only on the network seed and its own name.
std::uint64_t derive_seed(std::uint64_t parent, std::string_view key);
/// A child seed from a parent seed and a counter (a random process's step), so that the
/// draws of any step can be made on their own, in any order.
std::uint64_t derive_seed_at(std::uint64_t parent, std::uint64_t index);

}  // namespace nefsim
