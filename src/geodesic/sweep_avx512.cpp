// The sweep kernels for CPUs with AVX-512F (sweep_kernels.h): a row is one
// 512-bit register, and a push compares into a mask register and stores
// only the lanes that drop. This file is compiled with -mavx512f on x86-64
// (src/geodesic/CMakeLists.txt) and runs only where cpu_isa() says so.

#include "geodesic/sweep_kernels.h"

#if defined(__AVX512F__)
#include <immintrin.h>

namespace topomatch::sweep_kernels {
namespace {

// Arithmetic in vector extensions, so that the minimum accumulates in place
// (GCC 12 adds a register copy per arc with the intrinsic, whose header
// also trips a false -Wmaybe-uninitialized); comparisons into masks.
using Lanes = std::uint32_t __attribute__((vector_size(kRowBytes)));

struct Avx512Row {
  Lanes x;
  static Avx512Row load(const unsigned char* row) { return {reinterpret_cast<Lanes>(_mm512_load_si512(row))}; }
  void store(unsigned char* row) const { _mm512_store_si512(row, reinterpret_cast<__m512i>(x)); }
  Avx512Row min_through(const unsigned char* row, std::uint32_t length) const {
    const Lanes through = load(row).x + length;
    return {x < through ? x : through};
  }
  bool differs(const Avx512Row& o) const {
    return _mm512_cmpneq_epu32_mask(reinterpret_cast<__m512i>(x), reinterpret_cast<__m512i>(o.x)) != 0;
  }
  bool push_to(unsigned char* row, std::uint32_t length) const {
    const __m512i through = reinterpret_cast<__m512i>(x + length);
    const __mmask16 lower = _mm512_cmplt_epu32_mask(through, _mm512_load_si512(row));
    _mm512_mask_store_epi32(row, lower, through);
    return lower != 0;
  }
};

}  // namespace

std::uint64_t pull_avx512(const Sweep& s) { return pull_passes<Avx512Row>(s); }
std::uint64_t push_avx512(const Sweep& s) { return push_passes<Avx512Row>(s); }

}  // namespace topomatch::sweep_kernels
#endif
