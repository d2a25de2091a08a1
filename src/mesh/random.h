#pragma once
// The random streams of the generated collections (mesh/synth.h,
// mesh/articulated.h): SplitMix64, small and the same on every standard
// library (std:: distributions are not), so collections match across platforms.

#include <cstdint>

namespace topomatch {

class SplitMix64 {
public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  /// Uniform in [lo, hi), from the top 53 bits.
  double uniform(double lo, double hi) { return lo + (hi - lo) * (static_cast<double>(next() >> 11) * 0x1.0p-53); }
  /// In [lo, hi] (modulo bias accepted: the ranges are tiny).
  unsigned integer(unsigned lo, unsigned hi) { return lo + static_cast<unsigned>(next() % (hi - lo + 1)); }

private:
  std::uint64_t state_;
};

}  // namespace topomatch
