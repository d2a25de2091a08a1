// The mu picture with its colour bar (render_scalar_picture) and the legend as
// data (scalar_legend); docs/rendering.md, "mu".

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "render/cairo_api.h"
#include "render/cairo_util.h"
#include "render/raster.h"
#include "render/render.h"

namespace topomatch {

namespace {

constexpr int min_legend_width = 160;
constexpr int min_legend_height = 100;

// Values closer than this to an end of the unit bar count as reaching it.
constexpr double reach_tolerance = 1e-6;

std::string tick_label(double v) { return fmt::format("{:.2f}", v); }

// Where value v lies on the bar, 0 = red end, 1 = blue end.
double bar_position(const ScalarLegend& legend, double v) {
  return (v - legend.bar_low) / (legend.bar_high - legend.bar_low);
}

std::string unit_note(const ScalarLegend& legend) {
  const bool low = legend.present_low > reach_tolerance;
  const bool high = legend.present_high < 1 - reach_tolerance;
  if (!low && !high) return {};
  if (low && high) {
    return fmt::format("values lie in [{:.2f}, {:.2f}]: neither end of the colour bar is reached", legend.present_low,
                       legend.present_high);
  }
  if (high) return fmt::format("largest value {:.2f}: the blue end is not reached", legend.present_high);
  return fmt::format("smallest value {:.2f}: the red end is not reached", legend.present_low);
}

struct Layout {
  int mesh_width = 0, mesh_height = 0;
  double font = 0;
  double bar_x = 0, bar_y = 0, bar_w = 0, bar_h = 0;
};

Layout legend_layout(const RenderOptions& o, bool has_note) {
  Layout l;
  l.font = std::clamp(o.font_size * std::min(o.width, o.height) / 600.0, 9.0, o.font_size);
  const int column = static_cast<int>(std::lround(std::clamp(0.16 * o.width, 70.0, 120.0)));
  const int note_height = has_note ? static_cast<int>(std::lround(l.font * 1.8)) : 0;
  l.mesh_width = o.width - column;
  l.mesh_height = o.height - note_height;
  l.bar_w = std::max(8.0, l.font * 0.9);
  l.bar_x = l.mesh_width + l.font * 0.6;
  l.bar_y = l.font * 2.4;
  l.bar_h = std::max(10.0, l.mesh_height - l.bar_y - l.font * 1.2);
  return l;
}

// Ticks and labels right of the bar; a bracket left of it over the values present.
void draw_marks(cairo_t* cr, const Layout& l, const ScalarLegend& legend) {
  const Color ink{0.1, 0.1, 0.1};
  set_color(cr, ink);
  set_font(cr, l.font * 0.85);
  for (const auto& [value, label] : legend.ticks) {
    const double y = l.bar_y + l.bar_h * (1 - bar_position(legend, value));
    cairo().cairo_move_to(cr, l.bar_x + l.bar_w, y);
    cairo().cairo_line_to(cr, l.bar_x + l.bar_w + l.font * 0.3, y);
    cairo().cairo_stroke(cr);
    draw_text(cr, label, l.bar_x + l.bar_w + l.font * 0.45, y + l.font * 0.3, Align::left);
  }
  const double x = l.bar_x - l.font * 0.3;
  const double y_low = l.bar_y + l.bar_h * (1 - bar_position(legend, legend.present_low));
  const double y_high = l.bar_y + l.bar_h * (1 - bar_position(legend, legend.present_high));
  cairo().cairo_set_line_width(cr, 2.0);
  cairo().cairo_move_to(cr, x, y_low);
  cairo().cairo_line_to(cr, x, y_high);
  cairo().cairo_stroke(cr);
}

void draw_legend(cairo_t* cr, const Layout& l, const ScalarLegend& legend, const ScalarPictureOptions& picture,
                 const RenderOptions& o) {
  draw_vertical_ramp(cr, l.bar_x, l.bar_y, l.bar_w, l.bar_h, scalar_color);
  draw_marks(cr, l, legend);
  set_color(cr, {0.1, 0.1, 0.1});
  set_font(cr, l.font, true);
  draw_text(cr, fit_text(cr, picture.title, o.width - l.bar_x - 2), l.bar_x, l.font * 1.5, Align::left);
  if (!legend.note.empty()) {
    std::string note = legend.note;
    if (!picture.normalisation.empty()) note += " (" + picture.normalisation + ")";
    set_font(cr, l.font * 0.85);
    const double baseline = o.height - l.font * 0.6;
    draw_text(cr, fit_text(cr, note, o.width - l.font), l.font * 0.5, baseline, Align::left);
  }
}

// Colour-ramp positions of the values under the legend's bar.
std::vector<double> ramp_positions(const std::vector<double>& values, const ScalarLegend& legend) {
  std::vector<double> t;
  t.reserve(values.size());
  for (double v : values) t.push_back(bar_position(legend, v));
  return t;
}

Image paint_scalar(const TriMesh& mesh, const std::vector<double>& colour_positions, const std::vector<double>& values,
                   std::uint32_t range_count, const RenderOptions& options) {
  const Camera cam = fit_camera(mesh, options.width, options.height, options);
  MeshPaint paint;
  paint.vertex_colors.reserve(colour_positions.size());
  for (double t : colour_positions) paint.vertex_colors.push_back(scalar_color(t));
  std::vector<double> levels;
  for (std::uint32_t k = 1; k < range_count; ++k) levels.push_back(static_cast<double>(k) / range_count);
  paint.lines = contour_segments(mesh, values, levels);
  return rasterize(mesh, paint, cam, options);
}

void check_scalar_input(const TriMesh& mesh, const std::vector<double>& values, std::uint32_t range_count) {
  if (values.size() != mesh.vertex_count()) {
    throw InputError(fmt::format("render mu: {} values for {} vertices", values.size(), mesh.vertex_count()));
  }
  if (range_count > 4096) throw InputError("render mu: at most 4096 ranges can be drawn");
}

}  // namespace

ScalarLegend scalar_legend(const std::vector<double>& values, ColorScale scale) {
  if (values.empty()) throw InputError("render mu: no values");
  ScalarLegend legend;
  legend.present_low = values.front();
  legend.present_high = values.front();
  for (double v : values) {
    if (!std::isfinite(v)) throw InputError("render mu: a value is not finite");
    legend.present_low = std::min(legend.present_low, v);
    legend.present_high = std::max(legend.present_high, v);
  }
  if (scale == ColorScale::unit) {
    legend.present_low = std::clamp(legend.present_low, 0.0, 1.0);  // colours clamp too
    legend.present_high = std::clamp(legend.present_high, 0.0, 1.0);
    for (double v : {0.0, 0.25, 0.5, 0.75, 1.0}) legend.ticks.emplace_back(v, tick_label(v));
    legend.note = unit_note(legend);
    return legend;
  }
  legend.bar_low = legend.present_low;
  legend.bar_high = legend.present_high;
  if (legend.bar_high - legend.bar_low <= 1e-12) {
    legend.bar_low -= 0.5;
    legend.bar_high += 0.5;
  }
  for (int k = 0; k <= 4; ++k) {
    const double v = legend.bar_low + (legend.bar_high - legend.bar_low) * k / 4.0;
    legend.ticks.emplace_back(v, tick_label(v));
  }
  legend.note = "colours stretched over the values present";
  return legend;
}

Image render_scalar(const TriMesh& mesh, const std::vector<double>& values, std::uint32_t range_count,
                    const RenderOptions& options) {
  check_scalar_input(mesh, values, range_count);
  return paint_scalar(mesh, values, values, range_count, options);
}

Image render_scalar_picture(const TriMesh& mesh, const std::vector<double>& values, std::uint32_t range_count,
                            const RenderOptions& options, const ScalarPictureOptions& picture) {
  check_scalar_input(mesh, values, range_count);
  const ScalarLegend legend = scalar_legend(values, picture.scale);
  const std::vector<double> positions = ramp_positions(values, legend);
  if (!picture.legend) return paint_scalar(mesh, positions, values, range_count, options);
  if (options.width < min_legend_width || options.height < min_legend_height) {
    throw InputError(
        fmt::format("render mu: a picture with a colour bar needs at least {} x {} pixels (or --no-legend)",
                    min_legend_width, min_legend_height));
  }
  const Layout layout = legend_layout(options, !legend.note.empty());
  RenderOptions mesh_view = options;
  mesh_view.width = layout.mesh_width;
  mesh_view.height = layout.mesh_height;
  const Image mesh_image = paint_scalar(mesh, positions, values, range_count, mesh_view);
  Canvas canvas = make_canvas(options.width, options.height, options.background, "render mu");
  paint_image(canvas.cr.get(), mesh_image, 0, 0);
  draw_legend(canvas.cr.get(), layout, legend, picture, options);
  return image_from_surface(canvas.surface.get());
}

}  // namespace topomatch
