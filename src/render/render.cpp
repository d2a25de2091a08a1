#include "render/render.h"

#include <fmt/format.h>
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <tuple>

#include "common/error.h"
#include "render/cairo_api.h"
#include "render/cairo_util.h"
#include "render/raster.h"

namespace topomatch {

namespace {

void check_mesh(const TriMesh& mesh, const char* what) {
  if (mesh.triangle_count() == 0) throw InputError(fmt::format("{}: the mesh has no triangles", what));
  for (const Triangle& t : mesh.triangles) {
    for (std::uint32_t v : t) {
      if (v >= mesh.vertex_count()) throw InputError(fmt::format("{}: a triangle names a missing vertex", what));
    }
  }
}

// Rows are the principal axes (largest spread first), right-handed, each
// signed so that the area-weighted third moment along it is >= 0.
std::array<Vec3, 3> principal_axes(const TriMesh& mesh) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double total = 0;
  std::vector<std::pair<Eigen::Vector3d, double>> samples;
  samples.reserve(mesh.triangle_count());
  for (std::size_t i = 0; i < mesh.triangle_count(); ++i) {
    const Triangle& t = mesh.triangles[i];
    const Vec3 c = (mesh.positions[t[0]] + mesh.positions[t[1]] + mesh.positions[t[2]]) * (1.0 / 3.0);
    const double w = triangle_area(mesh, i);
    samples.emplace_back(Eigen::Vector3d(c[0], c[1], c[2]), w);
    mean += w * samples.back().first;
    total += w;
  }
  if (!(total > 0)) return {Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}};
  mean /= total;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& [p, w] : samples) cov += w * (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
  std::array<Eigen::Vector3d, 3> axes = {solver.eigenvectors().col(2), solver.eigenvectors().col(1),
                                         solver.eigenvectors().col(0)};
  for (int k = 0; k < 2; ++k) {
    double third = 0;
    for (const auto& [p, w] : samples) third += w * std::pow((p - mean).dot(axes[k]), 3);
    // Ties (symmetric shapes): make the largest component positive.
    if (std::abs(third) < 1e-12 * total) {
      Eigen::Index i;
      axes[k].cwiseAbs().maxCoeff(&i);
      if (axes[k][i] < 0) axes[k] = -axes[k];
    } else if (third < 0) {
      axes[k] = -axes[k];
    }
  }
  axes[2] = axes[0].cross(axes[1]);
  std::array<Vec3, 3> out;
  for (int k = 0; k < 3; ++k) out[k] = {axes[k][0], axes[k][1], axes[k][2]};
  return out;
}

Vec3 normalized(const Vec3& v) {
  const double n = norm(v);
  return n > 0 ? v * (1.0 / n) : v;
}

// The pixels of `image` are the mesh; returns a canvas holding it for overlays.
Canvas canvas_from(const Image& image) {
  Canvas canvas;
  canvas.surface = surface_from_image(image);
  canvas.cr.reset(cairo().cairo_create(canvas.surface.get()));
  return canvas;
}

void draw_caption(cairo_t* cr, const std::string& caption, double center_x, double top, double max_width,
                  double font_size) {
  set_font(cr, font_size);
  set_color(cr, {0.1, 0.1, 0.1});
  double y = top + font_size;
  for (const std::string& line : split_lines(caption)) {
    draw_text(cr, fit_text(cr, line, max_width), center_x, y, Align::center);
    y += font_size * 1.3;
  }
}

}  // namespace

std::array<double, 2> Camera::project(const Vec3& p) const {
  const Vec3 d = p - center;
  return {width / 2.0 + dot(d, right) * pixels_per_unit, height / 2.0 - dot(d, up) * pixels_per_unit};
}

Camera fit_camera(const TriMesh& mesh, int width, int height, const RenderOptions& options) {
  check_image_size(width, height, "render");
  check_mesh(mesh, "render");
  if (!(options.margin >= 0 && options.margin < 0.5)) throw InputError("render: margin must be in [0, 0.5)");
  Vec3 lo = mesh.positions[mesh.triangles[0][0]], hi = lo;
  for (const Triangle& t : mesh.triangles) {
    for (std::uint32_t v : t) {
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], mesh.positions[v][k]);
        hi[k] = std::max(hi[k], mesh.positions[v][k]);
      }
    }
  }
  Camera cam;
  cam.width = width;
  cam.height = height;
  cam.center = (lo + hi) * 0.5;
  double r = 0;
  for (const Triangle& t : mesh.triangles) {
    for (std::uint32_t v : t) r = std::max(r, distance(mesh.positions[v], cam.center));
  }
  cam.radius = r > 0 ? r : 1.0;

  const double yaw = options.yaw_degrees * std::numbers::pi / 180.0;
  const double pitch = options.pitch_degrees * std::numbers::pi / 180.0;
  const Vec3 toward{std::sin(yaw) * std::cos(pitch), std::sin(pitch), std::cos(yaw) * std::cos(pitch)};
  const Vec3 right{std::cos(yaw), 0, -std::sin(yaw)};
  const Vec3 up = normalized(cross(toward, right));
  if (options.principal_axes) {
    // A view vector given in the principal frame, expressed in model space.
    const std::array<Vec3, 3> axes = principal_axes(mesh);
    auto to_model = [&](const Vec3& v) { return axes[0] * v[0] + axes[1] * v[1] + axes[2] * v[2]; };
    cam.right = to_model(right);
    cam.up = to_model(up);
    cam.toward_viewer = to_model(toward);
  } else {
    cam.right = right;
    cam.up = up;
    cam.toward_viewer = toward;
  }
  cam.pixels_per_unit = std::min(width, height) * (1.0 - 2.0 * options.margin) / (2.0 * cam.radius);
  return cam;
}

std::vector<std::array<Vec3, 2>> contour_segments(const TriMesh& mesh, const std::vector<double>& values,
                                                  const std::vector<double>& levels) {
  if (values.size() != mesh.vertex_count()) {
    throw InputError(fmt::format("contours: {} values for {} vertices", values.size(), mesh.vertex_count()));
  }
  std::vector<std::array<Vec3, 2>> segments;
  for (const Triangle& t : mesh.triangles) {
    const double lo = std::min({values[t[0]], values[t[1]], values[t[2]]});
    const double hi = std::max({values[t[0]], values[t[1]], values[t[2]]});
    for (double level : levels) {
      if (level < lo || level > hi) continue;
      Vec3 ends[2];
      int found = 0;
      for (int e = 0; e < 3; ++e) {
        const std::uint32_t a = t[e], b = t[(e + 1) % 3];
        const bool above_a = values[a] >= level, above_b = values[b] >= level;
        if (above_a == above_b) continue;
        const double s = (level - values[a]) / (values[b] - values[a]);
        ends[found++] = lerp(mesh.positions[a], mesh.positions[b], s);
      }
      // Binary classification of three corners gives 0 or 2 crossings.
      if (found == 2) segments.push_back({ends[0], ends[1]});
    }
  }
  return segments;
}

Image render_plain(const TriMesh& mesh, const RenderOptions& options) {
  const Camera cam = fit_camera(mesh, options.width, options.height, options);
  return rasterize(mesh, MeshPaint{}, cam, options);
}

GraphView graph_view(const Mrg& mrg, const TriMesh& mesh, std::uint32_t level) {
  if (mrg.level_offsets.size() < 2 || level + 1 >= mrg.level_offsets.size()) {
    throw InputError(fmt::format("render mrg: level {} does not exist (the MRG has levels 0 to {})", level,
                                 mrg.level_offsets.size() < 2 ? 0 : mrg.level_offsets.size() - 2));
  }
  if (!mrg.has_parts()) throw InputError("render mrg: the MRG was built without parts (keep_parts)");
  const std::uint32_t finest = static_cast<std::uint32_t>(mrg.level_offsets.size() - 2);
  const std::uint32_t finest_begin = mrg.level_begin(finest);
  const std::uint32_t finest_count = mrg.level_end(finest) - finest_begin;
  if (mrg.part_offsets.size() != finest_count + 1 || mrg.part_offsets.back() != mrg.part_triangles.size() ||
      mrg.vertex_mu_n.size() != mesh.vertex_count() || mrg.level_offsets.back() != mrg.nodes.size()) {
    throw InputError("render mrg: the MRG's parts do not fit the mesh");
  }
  const std::uint32_t begin = mrg.level_begin(level);
  const std::uint32_t count = mrg.level_end(level) - begin;

  // (triangle, local node) pairs: the union of finest descendants' triangles.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> members;
  members.reserve(mrg.part_triangles.size());
  for (std::uint32_t k = 0; k < finest_count; ++k) {
    std::uint32_t id = finest_begin + k;
    while (mrg.nodes[id].level > level) {
      const NodeId parent = mrg.nodes[id].parent;
      if (!parent.valid() || parent.index() >= mrg.nodes.size() ||
          mrg.nodes[parent.index()].level + 1 != mrg.nodes[id].level) {
        throw InputError("render mrg: a node's parent is missing or not one level up");
      }
      id = static_cast<std::uint32_t>(parent.index());
    }
    if (id < begin || id >= begin + count) throw InputError("render mrg: a node's ancestor is outside its level");
    for (std::uint32_t j = mrg.part_offsets[k]; j < mrg.part_offsets[k + 1]; ++j) {
      if (mrg.part_triangles[j] >= mesh.triangle_count()) {
        throw InputError("render mrg: a part names a triangle the mesh does not have");
      }
      members.emplace_back(mrg.part_triangles[j], id - begin);
    }
  }
  std::sort(members.begin(), members.end());
  members.erase(std::unique(members.begin(), members.end()), members.end());

  GraphView view;
  view.triangle_node.assign(mesh.triangle_count(), -1);
  view.node_ranges.resize(count);
  for (std::uint32_t i = 0; i < count; ++i) view.node_ranges[i] = mrg.nodes[begin + i].range;
  const double ranges = std::ldexp(1.0, static_cast<int>(level));
  std::vector<bool> holds(mesh.triangle_count(), false);
  std::vector<Vec3> weighted(count, Vec3{0, 0, 0});
  std::vector<double> weight(count, 0.0);
  for (const auto& [tri, node] : members) {
    const Triangle& t = mesh.triangles[tri];
    const double mu = (mrg.vertex_mu_n[t[0]] + mrg.vertex_mu_n[t[1]] + mrg.vertex_mu_n[t[2]]) / 3.0;
    const double r = std::min(std::floor(mu * ranges), ranges - 1);
    const bool h = r == view.node_ranges[node];
    // members is sorted by (triangle, node): the first holder wins, else the first node.
    if (view.triangle_node[tri] < 0 || (h && !holds[tri])) {
      view.triangle_node[tri] = static_cast<std::int32_t>(node);
      holds[tri] = h;
    }
    const double a = triangle_area(mesh, tri);
    const Vec3 c = (mesh.positions[t[0]] + mesh.positions[t[1]] + mesh.positions[t[2]]) * (1.0 / 3.0);
    weighted[node] = weighted[node] + c * a;
    weight[node] += a;
  }
  view.node_positions.resize(count);
  for (std::uint32_t i = 0; i < count; ++i) {
    view.node_positions[i] = weight[i] > 0 ? weighted[i] * (1.0 / weight[i]) : Vec3{0, 0, 0};
  }
  for (const REdge& e : mrg.edges) {
    const std::size_t a = e.lower.index(), b = e.upper.index();
    if (a >= begin && a < begin + count && b >= begin && b < begin + count)
      view.edges.emplace_back(static_cast<std::uint32_t>(a - begin), static_cast<std::uint32_t>(b - begin));
  }
  return view;
}

std::vector<std::uint32_t> graph_node_colors(const TriMesh& mesh, const GraphView& graph) {
  const std::size_t n = graph.node_positions.size();
  std::vector<std::pair<std::uint32_t, std::uint32_t>> adjacent;
  // Triangles sharing an edge: sort (edge, triangle) records.
  std::vector<std::tuple<std::uint32_t, std::uint32_t, std::int32_t>> sides;
  sides.reserve(mesh.triangle_count() * 3);
  for (std::size_t i = 0; i < mesh.triangle_count(); ++i) {
    const std::int32_t node = i < graph.triangle_node.size() ? graph.triangle_node[i] : -1;
    if (node < 0) continue;
    const Triangle& t = mesh.triangles[i];
    for (int e = 0; e < 3; ++e) {
      const auto [a, b] = std::minmax(t[e], t[(e + 1) % 3]);
      sides.emplace_back(a, b, node);
    }
  }
  std::sort(sides.begin(), sides.end());
  for (std::size_t i = 0; i + 1 < sides.size(); ++i) {
    const auto& [a, b, p] = sides[i];
    for (std::size_t j = i + 1; j < sides.size() && std::get<0>(sides[j]) == a && std::get<1>(sides[j]) == b; ++j) {
      const std::int32_t q = std::get<2>(sides[j]);
      if (q != p) adjacent.emplace_back(std::min(p, q), std::max(p, q));
    }
  }
  for (const auto& [a, b] : graph.edges) adjacent.emplace_back(std::min(a, b), std::max(a, b));
  std::sort(adjacent.begin(), adjacent.end());
  adjacent.erase(std::unique(adjacent.begin(), adjacent.end()), adjacent.end());
  std::vector<std::vector<std::uint32_t>> lower(n);
  for (const auto& [a, b] : adjacent) {
    if (a != b && b < n) lower[b].push_back(a);
  }
  // Greedy, but each node starts its search at its own index (mod a cycle of
  // colours) so that a picture uses many tints, not just two or three.
  constexpr std::uint32_t cycle = 12;
  std::vector<std::uint32_t> color(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<std::uint32_t> taken;
    for (std::uint32_t j : lower[i]) taken.push_back(color[j]);
    std::uint32_t c = static_cast<std::uint32_t>(i % cycle);
    while (std::find(taken.begin(), taken.end(), c) != taken.end()) ++c;
    color[i] = c;
  }
  return color;
}

Image render_graph(const TriMesh& mesh, const GraphView& graph, const RenderOptions& options) {
  const Camera cam = fit_camera(mesh, options.width, options.height, options);
  if (graph.triangle_node.size() != mesh.triangle_count()) {
    throw InputError(
        fmt::format("render mrg: {} node ids for {} triangles", graph.triangle_node.size(), mesh.triangle_count()));
  }
  const std::size_t n = graph.node_positions.size();
  for (std::int32_t id : graph.triangle_node) {
    if (id < -1 || (id >= 0 && static_cast<std::size_t>(id) >= n)) {
      throw InputError(fmt::format("render mrg: triangle node id {} is not a node (there are {})", id, n));
    }
  }
  for (const auto& [a, b] : graph.edges) {
    if (a >= n || b >= n) throw InputError(fmt::format("render mrg: edge ({}, {}) names a missing node", a, b));
  }
  const std::vector<std::uint32_t> colors = graph_node_colors(mesh, graph);
  MeshPaint paint;
  paint.triangle_colors.reserve(mesh.triangle_count());
  for (std::int32_t id : graph.triangle_node) {
    paint.triangle_colors.push_back(id < 0 ? options.surface_color : palette_color(colors[id]));
  }
  Canvas canvas = canvas_from(rasterize(mesh, paint, cam, options));
  cairo_t* cr = canvas.cr.get();
  cairo().cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  // R-edges: a white halo under a dark line keeps them visible on any tint.
  const double edge_width = std::max(1.5, options.line_width * 1.25);
  for (int pass = 0; pass < 2; ++pass) {
    cairo().cairo_set_line_width(cr, pass == 0 ? edge_width + 2.0 : edge_width);
    set_color(cr, pass == 0 ? Color{1, 1, 1} : Color{0.08, 0.08, 0.08});
    for (const auto& [a, b] : graph.edges) {
      const auto pa = cam.project(graph.node_positions[a]);
      const auto pb = cam.project(graph.node_positions[b]);
      cairo().cairo_move_to(cr, pa[0], pa[1]);
      cairo().cairo_line_to(cr, pb[0], pb[1]);
      cairo().cairo_stroke(cr);
    }
  }
  cairo().cairo_set_line_width(cr, std::max(1.0, options.node_radius * 0.3));
  for (std::size_t i = 0; i < n; ++i) {
    const auto p = cam.project(graph.node_positions[i]);
    cairo().cairo_arc(cr, p[0], p[1], options.node_radius, 0, 2 * std::numbers::pi);
    set_color(cr, palette_color(colors[i]));
    cairo().cairo_fill_preserve(cr);
    set_color(cr, {0.05, 0.05, 0.05});
    cairo().cairo_stroke(cr);
  }
  return image_from_surface(canvas.surface.get());
}

Image render_correspondence(const TriMesh& mesh_a, const std::vector<std::int32_t>& parts_a, const TriMesh& mesh_b,
                            const std::vector<std::int32_t>& parts_b, const RenderOptions& options,
                            const std::string& caption_a, const std::string& caption_b) {
  check_image_size(options.width, options.height, "render parts");
  const bool captions = !caption_a.empty() || !caption_b.empty();
  const int caption_height =
      captions ? static_cast<int>(std::ceil(options.font_size * 1.3 *
                                                std::max(split_lines(caption_a).size(), split_lines(caption_b).size()) +
                                            options.font_size * 0.8))
               : 0;
  const int panel_w = options.width / 2;
  const int panel_h = options.height - caption_height;
  if (panel_w < 1 || panel_h < 1) {
    throw InputError(fmt::format("render parts: {} x {} is too small for two meshes and their captions", options.width,
                                 options.height));
  }
  Canvas canvas = make_canvas(options.width, options.height, options.background, "render parts");
  const TriMesh* meshes[2] = {&mesh_a, &mesh_b};
  const std::vector<std::int32_t>* parts[2] = {&parts_a, &parts_b};
  const std::string* caps[2] = {&caption_a, &caption_b};
  for (int side = 0; side < 2; ++side) {
    const TriMesh& mesh = *meshes[side];
    const Camera cam = fit_camera(mesh, panel_w, panel_h, options);
    if (parts[side]->size() != mesh.triangle_count()) {
      throw InputError(fmt::format("render parts: {} part ids for the {} triangles of mesh {}", parts[side]->size(),
                                   mesh.triangle_count(), side == 0 ? "A" : "B"));
    }
    MeshPaint paint;
    paint.triangle_colors.reserve(mesh.triangle_count());
    for (std::int32_t id : *parts[side]) {
      if (id < -1) throw InputError(fmt::format("render parts: part id {} (ids are >= 0, or -1 unmatched)", id));
      paint.triangle_colors.push_back(id < 0 ? unmatched_color : palette_color(static_cast<std::uint32_t>(id)));
    }
    const int x0 = side * panel_w;
    paint_image(canvas.cr.get(), rasterize(mesh, paint, cam, options), x0, 0);
    if (captions) {
      draw_caption(canvas.cr.get(), *caps[side], x0 + panel_w / 2.0, panel_h + options.font_size * 0.2, panel_w - 8.0,
                   options.font_size);
    }
  }
  return image_from_surface(canvas.surface.get());
}

namespace {

struct SheetLayout {
  int thumb = 0, pad = 0, caption_h = 0, header_h = 0, title_h = 0, cols = 1, rows = 1;
  int cell_w = 0, cell_h = 0, grid_x = 0, width = 0, height = 0;
};

SheetLayout sheet_layout(std::size_t result_count, const SheetOptions& options) {
  if (options.columns < 1) throw InputError("render sheet: columns must be at least 1");
  if (options.thumbnail_size < 16 || options.thumbnail_size > 2048) {
    throw InputError(
        fmt::format("render sheet: thumbnail size must be between 16 and 2048 (got {})", options.thumbnail_size));
  }
  if (options.caption_lines < 0 || options.caption_lines > 8) {
    throw InputError("render sheet: caption lines must be between 0 and 8");
  }
  const double font = options.view.font_size;
  SheetLayout l;
  l.thumb = options.thumbnail_size;
  l.pad = std::max(8, l.thumb / 16);
  l.caption_h = static_cast<int>(std::ceil(options.caption_lines * font * 1.3 + font * 0.5));
  l.header_h = static_cast<int>(std::ceil(font * 1.8));
  l.title_h = options.title.empty() ? 0 : static_cast<int>(std::ceil(font * 2.4));
  const int n = static_cast<int>(std::min<std::size_t>(result_count, 100000));
  l.cols = std::min(options.columns, std::max(1, n));
  l.rows = std::max(1, (n + l.cols - 1) / l.cols);
  l.cell_w = l.thumb + l.pad;
  l.cell_h = l.thumb + l.caption_h + l.pad;
  l.grid_x = l.pad + l.thumb + 3 * l.pad;
  l.width = l.grid_x + l.cols * l.cell_w;
  l.height = l.title_h + l.header_h + l.rows * l.cell_h + l.pad;
  return l;
}

}  // namespace

std::pair<int, int> sheet_size(std::size_t result_count, const SheetOptions& options) {
  const SheetLayout l = sheet_layout(result_count, options);
  return {l.width, l.height};
}

Image render_sheet(const SheetEntry& query, const std::vector<SheetEntry>& results, const SheetOptions& options) {
  const SheetLayout l = sheet_layout(results.size(), options);
  const double font = options.view.font_size;
  const int thumb = l.thumb, pad = l.pad, cols = l.cols, cell_w = l.cell_w, cell_h = l.cell_h, grid_x = l.grid_x;
  const int width = l.width, height = l.height, title_h = l.title_h, header_h = l.header_h;
  Canvas canvas = make_canvas(width, height, options.view.background, "render sheet");
  cairo_t* cr = canvas.cr.get();

  RenderOptions view = options.view;
  view.width = thumb;
  view.height = thumb;
  auto draw_entry = [&](const SheetEntry& entry, int x, int y) {
    paint_image(cr, render_plain(entry.mesh, view), x, y);
    cairo().cairo_rectangle(cr, x + 0.5, y + 0.5, thumb - 1.0, thumb - 1.0);
    cairo().cairo_set_line_width(cr, 1.0);
    set_color(cr, {0.82, 0.82, 0.82});
    cairo().cairo_stroke(cr);
    if (options.caption_lines > 0) draw_caption(cr, entry.caption, x + thumb / 2.0, y + thumb, thumb, font);
  };

  if (!options.title.empty()) {
    set_font(cr, font * 1.25, true);
    set_color(cr, {0.05, 0.05, 0.05});
    draw_text(cr, fit_text(cr, options.title, width - 2.0 * pad), pad, font * 1.7, Align::left);
  }
  set_font(cr, font, true);
  set_color(cr, {0.25, 0.25, 0.25});
  const double header_y = title_h + font * 1.3;
  draw_text(cr, "key", pad + thumb / 2.0, header_y, Align::center);
  draw_text(cr, results.empty() ? "no results" : "searched objects", grid_x, header_y, Align::left);
  const int top = title_h + header_h;
  draw_entry(query, pad, top);
  // A rule between the key and the results.
  cairo().cairo_set_line_width(cr, 1.0);
  set_color(cr, {0.7, 0.7, 0.7});
  cairo().cairo_move_to(cr, pad + thumb + 1.5 * pad + 0.5, top);
  cairo().cairo_line_to(cr, pad + thumb + 1.5 * pad + 0.5, height - pad);
  cairo().cairo_stroke(cr);
  for (std::size_t i = 0; i < results.size(); ++i) {
    const int col = static_cast<int>(i) % cols, row = static_cast<int>(i) / cols;
    draw_entry(results[i], grid_x + col * cell_w, top + row * cell_h);
  }
  return image_from_surface(canvas.surface.get());
}

}  // namespace topomatch
