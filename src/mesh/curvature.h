#pragma once
// Mean curvature per vertex, for the area-bin attribute of the MRG (paper
// section 7 names curvature among the further R-node attributes).

#include <vector>

#include "mesh/mesh.h"

namespace topomatch {

/// |H| per vertex from the cotangent Laplacian (|Delta x| / 2 over a third of
/// the incident triangle area), times sqrt(area(S) / 4 pi), the radius of the
/// sphere of the mesh's area: 1 everywhere on a sphere, scale-free, and
/// unchanged by bending that keeps a part's own shape (a limb's curvature
/// stays that of a tube). Vertices with no area get 0; on a boundary the
/// value includes the boundary's own term. Size vertex_count(); O(triangles).
std::vector<double> scaled_mean_curvature(const TriMesh& mesh);

}  // namespace topomatch
