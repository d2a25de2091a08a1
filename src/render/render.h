#pragma once
// Pictures of meshes: mu_n with its range boundaries (paper Figures 3, 4), an
// MRG level drawn over its mesh (Figures 2, 8), part correspondences (Figure
// 12) and search result sheets (Figure 14). Meshes are rasterized off screen
// with OSMesa (legacy OpenGL, no display needed); overlays and text are drawn
// with cairo. Both libraries are loaded on the first picture; every function
// here also throws InputError naming the library if it cannot be loaded. Every
// function takes plain inputs and is deterministic: the same input gives the
// same pixels. See docs/rendering.md.

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "mesh/mesh.h"
#include "reeb/mrg.h"
#include "render/color.h"
#include "render/image.h"

namespace topomatch {

/// How a mesh is viewed and drawn.
struct RenderOptions {
  int width = 800;  ///< output pixels (whole picture); InputError unless in [1, max_image_side]
  int height = 600;
  Color background{1, 1, 1};
  /// View direction: the camera looks at the bounding-sphere centre from
  /// direction (sin(yaw) cos(pitch), sin(pitch), cos(yaw) cos(pitch)), +y up.
  double yaw_degrees = 30;
  double pitch_degrees = 20;
  /// Turn the mesh first so its principal axes (largest spread first) lie
  /// along x, y, z: models from files come in any pose.
  bool principal_axes = false;
  /// Fraction of the shorter image side left empty around the bounding sphere.
  double margin = 0.04;
  bool lighting = true;                   ///< one headlight-like directional light plus ambient; off = flat colours
  int supersample = 3;                    ///< rasterize at this many times the size, then average (anti-aliasing); 1..4
  double line_width = 1.6;                ///< contour and R-edge lines, output pixels
  double node_radius = 5;                 ///< R-node dots, output pixels
  double font_size = 15;                  ///< captions, pixels
  Color surface_color{0.78, 0.80, 0.84};  ///< meshes drawn without a scalar or parts
};

/// An orthographic camera fitted to a mesh's bounding sphere.
struct Camera {
  Vec3 center{};                        ///< bounding-sphere centre (of the bounding box)
  double radius = 1;                    ///< bounding-sphere radius around center
  Vec3 right{}, up{}, toward_viewer{};  ///< orthonormal view frame in model space
  double pixels_per_unit = 1;
  int width = 1, height = 1;  ///< output pixels

  /// Output pixel coordinates (x right, y down, pixel centres at +0.5) of a
  /// model-space point, and its depth toward the viewer.
  std::array<double, 2> project(const Vec3& p) const;
};

/// The camera render_* uses for `mesh` in a width x height picture. The
/// principal_axes turn is folded into right/up/toward_viewer.
/// Throws InputError on an empty mesh or a bad size.
Camera fit_camera(const TriMesh& mesh, int width, int height, const RenderOptions& options);

/// Iso-contour line segments of a per-vertex scalar at each value in `levels`
/// (marching triangles: a vertex counts as above when value >= level). Each
/// triangle gives at most one segment per level. Throws InputError unless
/// values.size() == mesh.vertex_count().
std::vector<std::array<Vec3, 2>> contour_segments(const TriMesh& mesh, const std::vector<double>& values,
                                                  const std::vector<double>& levels);

/// mu_n on the mesh (paper Figures 3, 4): vertex colours from scalar_color,
/// interpolated over triangles, and black iso-contours at the K - 1 inner
/// range boundaries k / K (K = range_count; 0 or 1 draws none). values has one
/// entry per vertex, expected in [0, 1] (clamped). Throws InputError on a
/// size mismatch, an empty mesh or a bad image size.
Image render_scalar(const TriMesh& mesh, const std::vector<double>& values, std::uint32_t range_count,
                    const RenderOptions& options = {});

/// How a scalar picture maps values to colours.
enum class ColorScale {
  unit,    ///< value v gets scalar_color(v): the colours mean the same in every picture
  values,  ///< the values present are stretched over the whole ramp: min red, max blue
};

/// What render_scalar_picture draws besides the mesh.
struct ScalarPictureOptions {
  bool legend = true;  ///< a colour bar at the right and, if needed, a note under the mesh
  ColorScale scale = ColorScale::unit;
  std::string title = "mu_n";  ///< above the colour bar
  std::string normalisation;   ///< how the values were normalised, added to the note when it has one
};

/// A colour bar as plain data: which values its ends stand for, where the
/// values present lie on it, and its labels.
struct ScalarLegend {
  double bar_low = 0, bar_high = 1;                   ///< values at the red (bottom) and blue (top) ends
  double present_low = 0, present_high = 0;           ///< smallest and largest value present
  std::vector<std::pair<double, std::string>> ticks;  ///< value on the bar and its label, bottom first
  std::string note;                                   ///< under the mesh; empty when nothing needs saying
};

/// The legend of `values` (non-empty, finite) under `scale`. With the unit
/// scale the bar spans [0, 1] and, when the values stop short of an end
/// (mu_n = (mu - min mu) / max mu never reaches 1, paper section 4.1), the
/// note says which end is not reached and the values present. With the values scale the bar spans
/// [min, max] of the values (a constant field spans [v - 0.5, v + 0.5]).
/// Throws InputError on empty or non-finite values.
ScalarLegend scalar_legend(const std::vector<double>& values, ColorScale scale);

/// render_scalar with a legend and a choice of colour scale (`topomatch render
/// mu`). The range boundaries are always drawn at the values k / K, whatever
/// the colour scale. With legend off and the unit scale the pixels equal
/// render_scalar's. The mesh gets the picture less a colour-bar column (and a
/// note line when the legend has a note). Throws as render_scalar, and
/// InputError if a legend is asked for on a picture under 160 x 100 pixels.
Image render_scalar_picture(const TriMesh& mesh, const std::vector<double>& values, std::uint32_t range_count,
                            const RenderOptions& options = {}, const ScalarPictureOptions& picture = {});

/// One level of an MRG laid over its mesh, as plain data.
struct GraphView {
  std::vector<std::int32_t> triangle_node;  ///< per triangle: node index, or -1 (not drawn as a T-set)
  std::vector<Vec3> node_positions;         ///< per node: where its dot goes (T-set centroid)
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;  ///< R-edges between node indices
  std::vector<std::uint32_t> node_ranges;  ///< per node: mu_n-range index at the level (may be empty)
};

/// The GraphView of `level` (0 = coarsest) of an MRG built with parts, over
/// the mesh it was built on (PipelineResult::mesh). A node's T-set is the
/// union of the triangles of its finest descendants; a triangle split among
/// several nodes goes to the one whose range holds the mean mu_n of its
/// corners (ties: lowest id). A node's position is the area-weighted
/// centroid of its T-set. Edges are the level's same-level R-edges; node i
/// of the view is MRG node level_begin(level) + i.
/// Throws InputError if the level does not exist, the MRG has no parts, or
/// the parts do not fit the mesh.
GraphView graph_view(const Mrg& mrg, const TriMesh& mesh, std::uint32_t level);

/// An MRG level over its mesh (paper Figures 2, 8): each T-set tinted with a
/// palette colour (adjacent T-sets differ), R-nodes as dots at their
/// positions and R-edges as lines, both drawn on top of the surface.
/// Throws InputError if triangle_node does not have one entry per triangle,
/// names a node >= node_positions.size(), or an edge names a missing node.
Image render_graph(const TriMesh& mesh, const GraphView& graph, const RenderOptions& options = {});

/// Colour number (for palette_color) of every node of `graph`: a greedy
/// colouring in node order over T-set adjacency (triangles sharing an edge)
/// and R-edges, so neighbouring T-sets get different colours; node i tries
/// colour i mod 12 first, so that many tints are used.
std::vector<std::uint32_t> graph_node_colors(const TriMesh& mesh, const GraphView& graph);

/// Two meshes side by side, each fitted to its half of the picture
/// (paper Figure 12): triangles with the same part id get the same palette
/// colour in both, id -1 (unmatched) is grey. Captions, when not empty, go
/// under each mesh. Throws InputError if a part vector does not have one
/// entry per triangle or holds an id < -1.
Image render_correspondence(const TriMesh& mesh_a, const std::vector<std::int32_t>& parts_a, const TriMesh& mesh_b,
                            const std::vector<std::int32_t>& parts_b, const RenderOptions& options = {},
                            const std::string& caption_a = {}, const std::string& caption_b = {});

/// One model on a search sheet.
struct SheetEntry {
  TriMesh mesh;
  std::string caption;  ///< lines separated by '\n'
};

/// Layout of a search sheet.
struct SheetOptions {
  int columns = 5;           ///< results per row (>= 1)
  int thumbnail_size = 200;  ///< pixels per thumbnail (square)
  int caption_lines = 2;     ///< room under each thumbnail, lines of text
  std::string title;         ///< optional, drawn on top
  RenderOptions view;        ///< view, lighting, fonts; its width/height are ignored
};

/// Width and height in pixels of the sheet render_sheet draws for
/// `result_count` results (for fitting a sheet to a size). Same throws as
/// render_sheet for bad options.
std::pair<int, int> sheet_size(std::size_t result_count, const SheetOptions& options);

/// A search result sheet (paper Figure 14): the query (key) on the left,
/// the results in rank order in a grid to its right, each with its caption
/// (e.g. name and similarity) under it. Throws InputError on an empty mesh,
/// columns < 1 or a thumbnail size outside [16, 2048].
Image render_sheet(const SheetEntry& query, const std::vector<SheetEntry>& results, const SheetOptions& options = {});

/// The mesh alone in a neutral colour (thumbnails).
Image render_plain(const TriMesh& mesh, const RenderOptions& options = {});

}  // namespace topomatch
