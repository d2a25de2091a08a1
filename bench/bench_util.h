#pragma once
// Small helpers the benchmarks share.

#include <tbb/parallel_for.h>
#include <time.h>

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "db/database.h"
#include "fixtures/synthetic.h"
#include "reeb/mrg_io.h"

namespace topomatch::bench {

/// CPU time of this thread in microseconds: unlike wall time, not inflated
/// when the machine is shared and the process is preempted mid-measurement.
inline double thread_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

/// CPU time of the whole process (every thread) in milliseconds: what a
/// search costs on the machine, whatever else shares its cores.
inline double process_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

/// Writes a database of `n` synthetic MRG rows ("s0", "s1", ... from
/// fixtures/synthetic.h, paths /synthetic/NAME) at `path`, in one transaction.
inline void write_synthetic_database(const std::filesystem::path& path, std::size_t n) {
  std::vector<ModelRecord> rows(n);
  tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
    rows[i].name = "s" + std::to_string(i);
    rows[i].path = "/synthetic/" + rows[i].name;
    rows[i].hash = std::string(64, '0');
    rows[i].ok = true;
    const Mrg m = synthetic_mrg(i);
    rows[i].rnodes = m.nodes.size();
    rows[i].mrg = encode_mrg(m, false);
  });
  Database db = Database::open_for_writing(path, {}, false);
  db.put_all(rows);
}

/// The q-quantile (0 = min, 1 = max) by the lower index; 0 for no values.
inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

}  // namespace topomatch::bench
