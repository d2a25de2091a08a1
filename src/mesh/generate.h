#pragma once
// Meshes with known topology and geometry, for tests, benchmarks and `topomatch synth`.
// Every generator is deterministic: the same arguments give the same mesh.

#include <cstdint>

#include "mesh/mesh.h"

namespace topomatch {

/// Unit-radius icosphere centred at the origin: the icosahedron subdivided
/// 1-to-4 `subdivisions` times and projected to the sphere.
/// 10 * 4^s + 2 vertices, 20 * 4^s triangles. Throws InputError if s > 10.
TriMesh make_icosphere(unsigned subdivisions, double radius = 1.0);

/// Torus around the z axis: tube centre at distance major_radius, tube radius
/// minor_radius, a (major_segments x minor_segments) grid of quads split into
/// triangles. Throws InputError unless 0 < minor < major and both segment
/// counts are >= 3.
TriMesh make_torus(double major_radius, double minor_radius, unsigned major_segments, unsigned minor_segments);

}  // namespace topomatch
