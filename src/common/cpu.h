#pragma once
// Which vector instruction set the hand-vectorized kernels (Dijkstra's arc
// test, the sweeps of mu) may use. Every kernel gives the same integers, so
// the choice changes speed only, never a result.

namespace topomatch {

/// Ordered: each level includes the ones before it.
enum class CpuIsa { baseline, avx2, avx512 };

/// The best level this CPU supports (x86-64: AVX2, AVX-512F; elsewhere
/// baseline), capped by the environment variable TOPOMATCH_MAX_CPU_ISA
/// (`baseline`, `avx2` or `avx512`; unset or anything else caps nothing), so
/// that benchmarks and tests can run the kernels of a lesser CPU. Read on
/// every call: a kernel is chosen when a search object is made. Never throws.
CpuIsa cpu_isa();

}  // namespace topomatch
