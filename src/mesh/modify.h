#pragma once
// Mesh modifications for the robustness experiment of paper section 6.2
// (Table 1: Euclidean transformation, simplification, noise).

#include <array>
#include <cstdint>

#include "mesh/mesh.h"

namespace topomatch {

/// Simplifies to about target_ratio * triangle_count() triangles with
/// meshoptimizer's edge-collapse simplifier (topology preserving, error bound
/// 100% of the extents so that the target decides). When that stalls above
/// 1.5x the target (borders, seams, unwelded vertices) the sloppy simplifier
/// (vertex clustering, may change topology) is tried on the input and its
/// result kept if it is closer to the target. Only referenced vertices are
/// kept, in input order. Weld first (clean_mesh): unwelded seams cannot collapse.
/// Throws InputError unless 0 < target_ratio <= 1.
TriMesh simplify_mesh(const TriMesh& mesh, double target_ratio);

/// Row-major 3x3 rotation matrix (r[3 * row + col]) turning by `angle`
/// radians about `axis` (right-hand rule; axis need not be unit length).
/// Throws InputError if the axis is zero or anything is not finite.
std::array<double, 9> rotation_from_axis_angle(const Vec3& axis, double angle);

/// p -> scale * (rotation * p) + translation for every vertex; triangles
/// unchanged. `rotation` is row-major and must be a proper rotation
/// (orthonormal to 1e-6, determinant +1); scale must be finite and > 0.
/// Throws InputError otherwise.
TriMesh transform_mesh(const TriMesh& mesh, const std::array<double, 9>& rotation, const Vec3& translation,
                       double scale);

/// Adds independent N(0, sigma^2) noise to every coordinate of every vertex
/// (sigma in model units, e.g. 0.005 * bounding_box_diagonal). Deterministic:
/// std::mt19937_64 seeded with `seed`, Box-Muller on 53-bit uniforms, so the
/// same (mesh, sigma, seed) gives the same result on every platform with an
/// IEEE libm. Throws InputError unless sigma is finite and >= 0.
TriMesh add_gaussian_noise(const TriMesh& mesh, double sigma, std::uint64_t seed);

}  // namespace topomatch
