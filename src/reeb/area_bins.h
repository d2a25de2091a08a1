#pragma once
// The area-bin attribute (paper section 7, "additional attributes, such as
// ... curvature"): each R-node's a(m) split by the scaled mean curvature of
// its surface, so that matching counts only area of like kind as shared
// (match/match.h, docs/matching.md). Not in the paper's experiments.

#include <cstdint>

#include "mesh/mesh.h"
#include "reeb/mrg.h"

namespace topomatch {

/// Where a scaled mean curvature value h (mesh/curvature.h) falls among
/// `bins` octave bins: bin k is centred on h = 2^(k - 1.5) (a sphere, h = 1,
/// lies halfway between bins 1 and 2); between two centres the area is shared linearly in log2 h, a
/// fraction `upper` to bin + 1, so that a small change of curvature moves a
/// small share of area (no jump at a bin edge). Below the first centre (and
/// for h <= 0 or NaN) all goes to bin 0, above the last to the last bin.
/// Precondition: bins >= 1.
struct CurvatureShare {
  std::uint32_t bin = 0;
  double upper = 0;  ///< in [0, 1); 0 when bin is the last
};
CurvatureShare curvature_share(double h, std::uint32_t bins);

/// Sets mrg.params.area_bins = bins and fills mrg.area_bins: the area of every
/// piece of a triangle in a finest T-set goes to the bins of that triangle's
/// mean corner curvature (curvature_share); each finest node's bins are then scaled to sum to
/// its a(m), and coarser nodes sum their children's (equation 2). `mesh` is
/// the mesh the MRG was built from (PipelineResult::mesh), and `mrg` must
/// have part data. Throws InputError if bins is 0 or above max_area_bins, if
/// the MRG has no part data, or if the part data do not fit the mesh.
void add_curvature_area_bins(Mrg& mrg, const TriMesh& mesh, std::uint32_t bins);

}  // namespace topomatch
