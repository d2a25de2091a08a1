#pragma once
// Off-screen rasterization of a coloured mesh with OSMesa, which is loaded on
// first use (osmesa.h). Internal to the render layer; render.h is the public face.

#include <array>
#include <vector>

#include "mesh/mesh.h"
#include "render/image.h"
#include "render/render.h"

namespace topomatch {

/// What to draw: per-vertex colours (interpolated) or per-triangle colours
/// (flat), or neither (options.surface_color); then line segments on the
/// surface, depth-tested so hidden lines stay hidden.
struct MeshPaint {
  std::vector<Color> vertex_colors;    ///< empty or one per vertex
  std::vector<Color> triangle_colors;  ///< empty or one per triangle
  std::vector<std::array<Vec3, 2>> lines;
  Color line_color{0, 0, 0};
};

/// The mesh as seen by `camera`, camera.width x camera.height pixels,
/// supersampled by options.supersample. Throws InputError if libOSMesa cannot
/// be loaded, Error if OSMesa fails.
Image rasterize(const TriMesh& mesh, const MeshPaint& paint, const Camera& camera, const RenderOptions& options);

}  // namespace topomatch
