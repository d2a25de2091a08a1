#pragma once
// Synthetic MRGs for tests and benchmarks of search at sizes where building
// real MRGs from meshes would take hours: a small icosphere carries a random
// smooth function in place of mu_n, and reeb/build.h turns it into a valid
// MRG (real T-sets, R-edges, parents and attributes, only mu_n is invented).

#include <cstdint>

#include "reeb/mrg.h"

namespace topomatch {

struct SyntheticMrgOptions {
  std::uint32_t rnum = 7;
  unsigned subdivisions = 2;  ///< icosphere subdivisions (162 vertices at 2)
  std::uint32_t classes = 20; ///< MRGs of one class share their function's shape
  double jitter = 0.15;       ///< within-class variation of the function
};

/// The MRG of model `index`: class index % classes, variation seeded by
/// index. Deterministic. Throws InputError on options out of range.
Mrg synthetic_mrg(std::uint64_t index, const SyntheticMrgOptions& options = {});

}  // namespace topomatch
