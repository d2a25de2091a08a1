#pragma once
// The Multiresolutional Reeb Graph (paper section 2.2 and 4.2) as plain data.
// Built by reeb/build.h, stored by reeb/mrg_io.h, matched by match/match.h.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/strong_id.h"

namespace topomatch {

/// Largest supported resolution number: the finest level has 2^(max_rnum - 1)
/// mu_n-ranges. The one limit: the pipeline, the builder, the readers, the
/// matcher and every front end reject larger rnum (reeb/params.h).
inline constexpr std::uint32_t max_rnum = 16;

/// Largest MrgParams::area_bins.
inline constexpr std::uint32_t max_area_bins = 32;

struct RNodeTag;
/// Index of an R-node in Mrg::nodes.
using NodeId = StrongId<RNodeTag>;

/// The attribute m-bar = (a(m), l(m)) of section 5.4; coarser attributes are
/// sums of their children's (equation 2).
struct Attribute {
  double a = 0;  ///< area ratio, divided by rnum
  double l = 0;  ///< mu_n-length ratio, divided by rnum

  Attribute& operator+=(const Attribute& o) {
    a += o.a;
    l += o.l;
    return *this;
  }
  friend Attribute operator+(Attribute x, const Attribute& y) { return x += y; }
  friend bool operator==(const Attribute&, const Attribute&) = default;
};

/// One R-node: a T-set (connected set of triangles) inside one mu_n-range.
struct RNode {
  std::uint32_t level = 0;  ///< 0 is the coarsest level, rnum - 1 the finest
  std::uint32_t range = 0;  ///< mu_n-range [range / 2^level, (range + 1) / 2^level)
  Attribute attr;
  double area = 0;    ///< absolute area of the T-set
  double mu_min = 0;  ///< min of mu_n over the T-set
  double mu_max = 0;  ///< max of mu_n over the T-set
  NodeId parent;      ///< invalid at level 0
};

/// An R-edge between two R-nodes. For same-level edges `lower` is in range r
/// and `upper` in range r + 1 of that level. For cross-level edges `lower`
/// and `upper` are on either side of a range boundary of the coarser level,
/// one node at level L and the other at level L - 1.
struct REdge {
  NodeId lower;
  NodeId upper;
  friend bool operator==(const REdge&, const REdge&) = default;
};

/// The function whose Reeb graph the MRG is (section 7: "the function mu can
/// be chosen for the particular object involved"). The builder takes the
/// values of any of them, normalised to [0, 1] per vertex (reeb/build.h).
enum class ScalarFunction : std::uint32_t {
  mu = 0,      ///< the integral of geodesic distance (sections 3, 4.1): the paper's, pose-invariant
  height = 1,  ///< the coordinate along MrgParams::height_axis (section 7: terrain, upright scans)
};
inline constexpr std::uint32_t scalar_function_count = 2;

/// "mu", "height"; the names of flags, JSON and messages.
std::string_view scalar_function_name(ScalarFunction f);

/// A unit direction in model coordinates.
using Direction = std::array<double, 3>;

/// The R-node attributes an MRG carries, one bit each (section 5.4; section 7
/// for further ones), recorded in MRG files from format version 4.
enum AttributeBit : std::uint32_t {
  attribute_a = 1,          ///< RNode::attr.a, area ratio (5.4)
  attribute_l = 2,          ///< RNode::attr.l, mu_n-length ratio (5.4)
  attribute_area_bins = 4,  ///< Mrg::area_bins, a(m) split by mean curvature (section 7)
};
inline constexpr std::uint32_t known_attributes = attribute_a | attribute_l | attribute_area_bins;

/// Every parameter of MRG construction, recorded in each MRG built with it;
/// two MRGs are comparable only if equal. The defaults are the paper's
/// configuration; flags, JSON keys, ranges and help: reeb/params.h.
struct MrgParams {
  std::uint32_t rnum = 7;             ///< resolution number (section 6): K = 2^(rnum-1) finest ranges
  double base_radius_factor = 0.005;  ///< r = sqrt(factor * area(S)) (section 4.1)
  bool resample = true;               ///< split edges longer than p (section 4.1, Figure 5)
  double resample_factor = 0.25;      ///< p = factor * r (docs/preprocessing.md); recorded as 0 without resampling
  bool shortcut_edges = true;         ///< Figure 6
  /// Denoising before resampling (not in the paper, 0 = off): curvature flow
  /// with length scale denoise * r (mesh/smooth.h, docs/preprocessing.md).
  double denoise = 0.0;
  /// Closing small holes after cleaning (not in the paper, 0 = off): every
  /// boundary loop whose closing patch has at most fill_holes * area(S) is
  /// closed (mesh/holes.h, docs/preprocessing.md).
  double fill_holes = 0.0;
  /// Section 7 (further attributes, not in the paper's experiments): a(m)
  /// split into this many bins of scaled mean curvature (reeb/area_bins.h,
  /// Mrg::area_bins); 0 = off, at most max_area_bins.
  std::uint32_t area_bins = 0;
  /// Section 7: the function whose Reeb graph is built; mu is the paper's.
  ScalarFunction scalar_function = ScalarFunction::mu;
  /// Unit direction of the height function; recorded as (0, 0, 1) unless
  /// scalar_function is height (pipeline.h mrg_params).
  Direction height_axis{0.0, 0.0, 1.0};
  friend bool operator==(const MrgParams&, const MrgParams&) = default;
};

/// The attributes every R-node of an MRG built with `params` carries:
/// a and l always, the area bins when params.area_bins > 0 (AttributeBit).
std::uint32_t attribute_set(const MrgParams& params);

/// Facts about the mesh an MRG came from, for `topomatch info` and the database.
struct MeshStats {
  std::uint64_t vertices = 0;            ///< after cleaning
  std::uint64_t triangles = 0;           ///< after cleaning
  std::uint64_t vertices_resampled = 0;  ///< after resampling
  std::uint64_t dropped_triangles = 0;   ///< zero-area or repeated-index triangles removed
  std::uint64_t welded_vertices = 0;     ///< coincident vertices merged away
  std::uint64_t shortcut_edges = 0;
  std::uint64_t base_vertices = 0;
  std::uint64_t components = 0;  ///< connected components of the cleaned mesh
  double area = 0;
  friend bool operator==(const MeshStats&, const MeshStats&) = default;
};

/// Calls f(name, field) for every field of MeshStats (const or not) in
/// declaration order; the names are the JSON keys and database columns.
/// The one list of MeshStats fields: readers, writers and printers iterate it.
template <class Stats, class F>
void for_each_field(Stats& s, F&& f) {
  f("vertices", s.vertices);
  f("triangles", s.triangles);
  f("vertices_resampled", s.vertices_resampled);
  f("dropped_triangles", s.dropped_triangles);
  f("welded_vertices", s.welded_vertices);
  f("shortcut_edges", s.shortcut_edges);
  f("base_vertices", s.base_vertices);
  f("components", s.components);
  f("area", s.area);
}

/// A Multiresolutional Reeb Graph.
///
/// Invariants (checked by validate_mrg):
/// - nodes are ordered by (level, range); level L holds nodes
///   [level_offsets[L], level_offsets[L + 1]); level_offsets.size() == rnum + 1;
/// - every node of level L > 0 has a parent at level L - 1 whose range is
///   range / 2; children[child_offsets[i] .. child_offsets[i + 1]) are the
///   children of node i, in increasing id order;
/// - edges are same-level R-edges, sorted, without duplicates;
///   cross_edges the R-edges between adjacent levels (section 4.2, last paragraph);
/// - each level's a and l sum to 1 / rnum.
struct Mrg {
  MrgParams params;
  MeshStats stats;
  std::vector<RNode> nodes;
  std::vector<std::uint32_t> level_offsets;
  std::vector<std::uint32_t> child_offsets;
  std::vector<NodeId> children;
  std::vector<REdge> edges;
  std::vector<REdge> cross_edges;

  /// Optional part data, needed to draw parts and correspondences, not to
  /// match. Either both empty or: vertex_mu_n has one entry per vertex of the
  /// (cleaned, resampled) mesh the MRG was built from, and
  /// part_triangles[part_offsets[k] .. part_offsets[k + 1]) are the triangles
  /// of that mesh that have a piece in the k-th finest-level node
  /// (node id level_offsets[rnum - 1] + k). part_offsets.size() == finest count + 1.
  std::vector<double> vertex_mu_n;
  std::vector<std::uint32_t> part_offsets;
  std::vector<std::uint32_t> part_triangles;

  /// a(m) split by params.area_bins bins of a surface quantity (section 7,
  /// reeb/area_bins.h): node i's bins are area_bins[i * params.area_bins ...],
  /// finite, >= 0, summing to nodes[i].attr.a; coarser nodes' bins are the
  /// sums of their children's (equation 2). Empty when params.area_bins is 0.
  std::vector<double> area_bins;

  std::uint32_t rnum() const { return params.rnum; }
  std::size_t node_count() const { return nodes.size(); }
  const RNode& node(NodeId id) const { return nodes[id.index()]; }
  std::uint32_t level_begin(std::uint32_t level) const { return level_offsets[level]; }
  std::uint32_t level_end(std::uint32_t level) const { return level_offsets[level + 1]; }
  bool has_parts() const { return !part_offsets.empty(); }
};

/// Checks every invariant listed on Mrg; throws InputError naming `what`
/// (a file name or "MRG") and the first violation found.
void validate_mrg(const Mrg& mrg, const std::string& what = "MRG");

}  // namespace topomatch
