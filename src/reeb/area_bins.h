#pragma once
// The area-bin attribute (paper section 7, "additional attributes, such as
// ... curvature"): each R-node's a(m) split by the scaled mean curvature of
// its surface, so that matching counts only area of like kind as shared
// (match/match.h, docs/matching.md). Not in the paper's experiments.

#include <cstdint>

#include "mesh/mesh.h"
#include "reeb/mrg.h"

namespace topomatch {

/// Bin of a scaled mean curvature value h (mesh/curvature.h) among `bins`:
/// octaves, bin k holding [2^(k-2), 2^(k-1)), bin 0 everything below 1/2
/// (and h <= 0 or NaN), the last bin everything above. Precondition: bins >= 1.
std::uint32_t curvature_bin(double h, std::uint32_t bins);

/// Sets mrg.params.area_bins = bins and fills mrg.area_bins: the area of every
/// piece of a triangle in a finest T-set goes to the bin of that triangle's
/// mean corner curvature; each finest node's bins are then scaled to sum to
/// its a(m), and coarser nodes sum their children's (equation 2). `mesh` is
/// the mesh the MRG was built from (PipelineResult::mesh), and `mrg` must
/// have part data. Throws InputError if bins is 0 or above max_area_bins, if
/// the MRG has no part data, or if the part data do not fit the mesh.
void add_curvature_area_bins(Mrg& mrg, const TriMesh& mesh, std::uint32_t bins);

}  // namespace topomatch
