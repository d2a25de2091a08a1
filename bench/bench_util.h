#pragma once
// Small helpers the benchmarks share.

#include <time.h>

#include <algorithm>
#include <cstddef>
#include <vector>

namespace topomatch::bench {

/// CPU time of this thread in microseconds: unlike wall time, not inflated
/// when the machine is shared and the process is preempted mid-measurement.
inline double thread_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

/// The q-quantile (0 = min, 1 = max) by the lower index; 0 for no values.
inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

}  // namespace topomatch::bench
