// The sweep kernels for CPUs with AVX2 (sweep_kernels.h): pulling on
// Halves as the AVX2 target compiles them (two registers a row), pushing
// with intrinsics (min, compare, mask: ~20 % less time per batch on the 1M
// torus than the lane folds of Halves). This file is compiled with -mavx2 on
// x86-64 (src/geodesic/CMakeLists.txt) and runs only where cpu_isa() says so.

#include "geodesic/sweep_kernels.h"

#if defined(__AVX2__)
#include <immintrin.h>

namespace topomatch::sweep_kernels {
namespace {

struct Avx2Push {
  __m256i lo, hi;
  static Avx2Push load(const unsigned char* row) {
    const auto* p = reinterpret_cast<const __m256i*>(row);
    return {_mm256_load_si256(p), _mm256_load_si256(p + 1)};
  }
  // The whole row is stored back: a masked store was no faster here, and
  // is slow on some AMD CPUs.
  bool push_to(unsigned char* row, std::uint32_t length) const {
    auto* p = reinterpret_cast<__m256i*>(row);
    const __m256i len = _mm256_set1_epi32(static_cast<int>(length));
    const __m256i to_lo = _mm256_load_si256(p), to_hi = _mm256_load_si256(p + 1);
    const __m256i lo_min = _mm256_min_epu32(_mm256_add_epi32(lo, len), to_lo);
    const __m256i hi_min = _mm256_min_epu32(_mm256_add_epi32(hi, len), to_hi);
    _mm256_store_si256(p, lo_min);
    _mm256_store_si256(p + 1, hi_min);
    const __m256i same = _mm256_and_si256(_mm256_cmpeq_epi32(lo_min, to_lo), _mm256_cmpeq_epi32(hi_min, to_hi));
    return _mm256_movemask_epi8(same) != -1;
  }
};

}  // namespace

std::uint64_t pull_avx2(const Sweep& s) { return pull_passes<Halves>(s); }
std::uint64_t push_avx2(const Sweep& s) { return push_passes<Avx2Push>(s); }

}  // namespace topomatch::sweep_kernels
#endif
