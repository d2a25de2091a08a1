// The sweep kernels for any CPU (sweep_kernels.h): Halves, in GCC vector
// extensions, as the baseline target compiles them.

#include "geodesic/sweep_kernels.h"

namespace topomatch::sweep_kernels {

std::uint64_t pull_baseline(const Sweep& s) { return pull_passes<Halves>(s); }
std::uint64_t push_baseline(const Sweep& s) { return push_passes<Halves>(s); }

}  // namespace topomatch::sweep_kernels
