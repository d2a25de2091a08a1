#include "render/plot.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/error.h"
#include "render/cairo_api.h"
#include "render/cairo_util.h"
#include "render/color.h"

namespace topomatch {

namespace {

constexpr Color ink{0.1, 0.1, 0.1};
constexpr Color divider_color{0.16, 0.42, 0.85};

struct MatrixGeometry {
  MatrixLayout layout;
  bool names = false;  ///< model names (else class names, if any)
  double label_w = 0;  ///< room for labels left of and above the matrix
  double title_h = 0;
  double pad = 0;
};

// Text widths need a cairo context; a 1x1 surface gives the same metrics.
double max_label_width(const std::vector<std::string>& labels, double font_size) {
  Canvas probe = make_canvas(1, 1, {1, 1, 1}, "render matrix");
  set_font(probe.cr.get(), font_size);
  double w = 0;
  for (const std::string& s : labels) w = std::max(w, text_width(probe.cr.get(), s));
  return w;
}

MatrixGeometry matrix_geometry(const std::vector<std::string>& names, const std::vector<std::string>& classes,
                               const MatrixOptions& options) {
  check_image_size(options.width, options.height, "render matrix");
  if (names.empty()) throw InputError("render matrix: the matrix has no models");
  if (!classes.empty() && classes.size() != names.size()) {
    throw InputError(fmt::format("render matrix: {} class labels for {} models", classes.size(), names.size()));
  }
  if (!(options.font_size >= 4 && options.font_size <= 200)) {
    throw InputError("render matrix: font size must be between 4 and 200");
  }
  const double font = options.font_size;
  const int n = static_cast<int>(names.size());
  MatrixGeometry g;
  g.pad = std::round(font * 0.8);
  g.title_h = options.title.empty() ? 0 : std::round(font * 2.4);
  const double legend_w = std::round(font * 7);
  auto try_layout = [&](bool with_names, double label_w) {
    MatrixGeometry t = g;
    t.names = with_names;
    t.label_w = std::min(label_w, 0.3 * std::min(options.width, options.height));
    const double left = g.pad + t.label_w + (t.label_w > 0 ? g.pad : 0);
    const double top = g.title_h + g.pad + t.label_w + (t.label_w > 0 ? g.pad : 0);
    const double avail = std::min(options.width - left - legend_w - g.pad, options.height - top - g.pad);
    t.layout.cell = avail > 0 ? static_cast<int>(std::floor(avail / n)) : 0;
    t.layout.x = static_cast<int>(left);
    t.layout.y = static_cast<int>(top);
    t.layout.count = n;
    return t;
  };
  if (options.model_names) {
    MatrixGeometry t = try_layout(true, max_label_width(names, font));
    if (t.layout.cell >= font * 1.05) return t;
  }
  MatrixGeometry t = try_layout(false, classes.empty() ? 0 : max_label_width(classes, font));
  if (t.layout.cell < 1) {
    throw InputError(
        fmt::format("render matrix: {} x {} pixels is too small for {} models", options.width, options.height, n));
  }
  return t;
}

// Label spans: runs of equal class labels [begin, end).
std::vector<std::pair<int, int>> class_runs(const std::vector<std::string>& classes) {
  std::vector<std::pair<int, int>> runs;
  for (int i = 0; i < static_cast<int>(classes.size()); ++i) {
    if (i == 0 || classes[i] != classes[i - 1]) runs.emplace_back(i, i + 1);
    else runs.back().second = i + 1;
  }
  return runs;
}

}  // namespace

double matrix_grey(double similarity, double floor) {
  if (similarity < floor) return 1.0;
  return 1.0 - std::min(1.0, (similarity - floor) / (1.0 - floor));
}

MatrixLayout matrix_layout(const std::vector<std::string>& names, const std::vector<std::string>& classes,
                           const MatrixOptions& options) {
  return matrix_geometry(names, classes, options).layout;
}

Image render_matrix(const std::vector<std::vector<double>>& matrix, const std::vector<std::string>& names,
                    const std::vector<std::string>& classes, const MatrixOptions& options) {
  if (!(options.floor >= 0 && options.floor < 1)) {
    throw InputError(fmt::format("render matrix: floor must be in [0, 1) (got {})", options.floor));
  }
  if (matrix.size() != names.size()) {
    throw InputError(fmt::format("render matrix: {} rows for {} models", matrix.size(), names.size()));
  }
  for (std::size_t i = 0; i < matrix.size(); ++i) {
    if (matrix[i].size() != names.size()) {
      throw InputError(
          fmt::format("render matrix: row {} has {} values for {} models", i, matrix[i].size(), names.size()));
    }
    for (double v : matrix[i]) {
      if (!std::isfinite(v)) throw InputError(fmt::format("render matrix: row {} holds a value that is not finite", i));
    }
  }
  const MatrixGeometry g = matrix_geometry(names, classes, options);
  const MatrixLayout& L = g.layout;
  const int n = L.count;
  const double font = options.font_size;
  Canvas canvas = make_canvas(options.width, options.height, {1, 1, 1}, "render matrix");
  cairo_t* cr = canvas.cr.get();

  if (!options.title.empty()) {
    set_font(cr, font * 1.3, true);
    set_color(cr, ink);
    draw_text(cr, fit_text(cr, options.title, options.width - 2 * g.pad), g.pad, font * 1.7, Align::left);
  }

  // Cells, crisp.
  cairo().cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double grey = matrix_grey(matrix[i][j], options.floor);
      if (grey >= 1.0) continue;
      cairo().cairo_set_source_rgb(cr, grey, grey, grey);
      cairo().cairo_rectangle(cr, L.x + j * L.cell, L.y + i * L.cell, L.cell, L.cell);
      cairo().cairo_fill(cr);
    }
  }
  const double side = static_cast<double>(n) * L.cell;
  cairo().cairo_set_antialias(cr, CAIRO_ANTIALIAS_DEFAULT);
  // Class dividers, then a frame.
  if (!classes.empty()) {
    cairo().cairo_set_line_width(cr, std::clamp(L.cell * 0.2, 1.0, 2.0));
    set_color(cr, divider_color);
    for (const auto& [b, e] : class_runs(classes)) {
      if (b == 0) continue;
      cairo().cairo_move_to(cr, L.x + b * L.cell, L.y);
      cairo().cairo_line_to(cr, L.x + b * L.cell, L.y + side);
      cairo().cairo_move_to(cr, L.x, L.y + b * L.cell);
      cairo().cairo_line_to(cr, L.x + side, L.y + b * L.cell);
    }
    cairo().cairo_stroke(cr);
  }
  cairo().cairo_set_line_width(cr, 1.0);
  set_color(cr, {0.35, 0.35, 0.35});
  cairo().cairo_rectangle(cr, L.x - 0.5, L.y - 0.5, side + 1, side + 1);
  cairo().cairo_stroke(cr);

  // Labels, at cell-index centres: rows right-aligned on the left, columns
  // rotated above. A label that would overlap the previous one is skipped.
  std::vector<std::pair<std::string, double>> labels;  // (text, centre in cells)
  if (g.names) {
    for (int i = 0; i < n; ++i) labels.emplace_back(names[i], i + 0.5);
  } else if (!classes.empty()) {
    for (const auto& [b, e] : class_runs(classes)) labels.emplace_back(classes[b], (b + e) * 0.5);
  }
  set_font(cr, font);
  set_color(cr, ink);
  double last_end = -1e9;
  for (const auto& [text, center] : labels) {
    const double c = center * L.cell;
    if (c - font * 0.55 < last_end) continue;
    last_end = c + font * 0.55;
    const std::string s = fit_text(cr, text, g.label_w);
    draw_text(cr, s, L.x - g.pad * 0.5, L.y + c + font * 0.35, Align::right);
    cairo().cairo_save(cr);
    cairo().cairo_translate(cr, L.x + c + font * 0.35, L.y - g.pad * 0.5);
    cairo().cairo_rotate(cr, -std::numbers::pi / 2);
    draw_text(cr, s, 0, 0, Align::left);
    cairo().cairo_restore(cr);
  }

  // Legend: a vertical ramp from the floor (white, bottom) to 1 (black, top).
  const double bar_x = L.x + side + g.pad * 2;
  const double bar_w = font * 1.4;
  const double bar_h = std::min(side, 16.0 * font);
  const double bar_y = L.y;
  draw_vertical_ramp(cr, bar_x, bar_y, bar_w, bar_h, [&](double t) {
    const double grey = matrix_grey(options.floor + (1.0 - options.floor) * t, options.floor);
    return Color{grey, grey, grey};
  });
  set_font(cr, font * 0.9);
  set_color(cr, ink);
  for (int k = 0; k <= 4; ++k) {
    const double v = options.floor + (1.0 - options.floor) * k / 4.0;
    const double y = bar_y + bar_h * (1.0 - k / 4.0);
    cairo().cairo_move_to(cr, bar_x + bar_w, y);
    cairo().cairo_line_to(cr, bar_x + bar_w + font * 0.3, y);
    cairo().cairo_stroke(cr);
    draw_text(cr, fmt::format("{:.2f}", v), bar_x + bar_w + font * 0.45, y + font * 0.3, Align::left);
  }
  draw_text(cr, "similarity", bar_x, bar_y + bar_h + font * 1.4, Align::left);
  if (options.floor > 0) {
    draw_text(cr, fmt::format("< {:.2f}: white", options.floor), bar_x, bar_y + bar_h + font * 2.6, Align::left);
  }
  return image_from_surface(canvas.surface.get());
}

PlotArea pr_plot_area(const PrOptions& options) {
  check_image_size(options.width, options.height, "render pr");
  const double font = options.font_size;
  PlotArea a;
  a.x0 = std::round(font * 4.2);
  a.x1 = options.width - std::round(font * 2.0);
  a.y0 = std::round(options.title.empty() ? font * 1.2 : font * 3.0);
  a.y1 = options.height - std::round(font * 3.4);
  if (a.x1 - a.x0 < 40 || a.y1 - a.y0 < 40) {
    throw InputError(fmt::format("render pr: {} x {} pixels is too small for a plot with {} px text", options.width,
                                 options.height, font));
  }
  return a;
}

Color pr_curve_color(std::size_t k) {
  static constexpr Color fixed[] = {{0.12, 0.38, 0.75}, {0.85, 0.33, 0.10}, {0.17, 0.60, 0.25}, {0.55, 0.25, 0.65},
                                    {0.70, 0.55, 0.05}, {0.05, 0.60, 0.65}, {0.80, 0.20, 0.45}, {0.40, 0.40, 0.40}};
  constexpr std::size_t count = sizeof(fixed) / sizeof(fixed[0]);
  return k < count ? fixed[k] : palette_color(static_cast<std::uint32_t>(k));
}

namespace {

void check_pr_input(const std::vector<PrCurve>& curves, const PrOptions& options) {
  if (curves.empty()) throw InputError("render pr: no curves to draw");
  for (const PrCurve& c : curves) {
    if (c.points.empty()) throw InputError(fmt::format("render pr: curve '{}' has no points", c.label));
    for (const auto& [r, p] : c.points) {
      if (!(r >= 0 && r <= 1 && p >= 0 && p <= 1)) {
        throw InputError(fmt::format("render pr: curve '{}' has a point ({}, {}) outside [0, 1]", c.label, r, p));
      }
    }
  }
  if (!(options.line_width > 0 && options.line_width < 50)) throw InputError("render pr: bad line width");
}

// The grid every 0.1 (crisp) and the frame.
void draw_pr_grid(cairo_t* cr, const PlotArea& A) {
  cairo().cairo_set_line_width(cr, 1.0);
  set_color(cr, {0.88, 0.88, 0.88});
  for (int k = 1; k < 10; ++k) {
    const auto [gx, gy] = A.to_pixel(k / 10.0, k / 10.0);
    cairo().cairo_move_to(cr, std::round(gx) + 0.5, A.y0);
    cairo().cairo_line_to(cr, std::round(gx) + 0.5, A.y1);
    cairo().cairo_move_to(cr, A.x0, std::round(gy) + 0.5);
    cairo().cairo_line_to(cr, A.x1, std::round(gy) + 0.5);
  }
  cairo().cairo_stroke(cr);
  set_color(cr, {0.2, 0.2, 0.2});
  cairo().cairo_rectangle(cr, A.x0 + 0.5, A.y0 + 0.5, A.x1 - A.x0, A.y1 - A.y0);
  cairo().cairo_stroke(cr);
}

// Ticks with their labels (every 0.2 when 0.1 would crowd them), the axis
// names and the title.
void draw_pr_axes(cairo_t* cr, const PlotArea& A, const PrOptions& options) {
  const double font = options.font_size;
  set_font(cr, font * 0.9);
  const bool dense = (A.x1 - A.x0) / 10 > font * 2.4;
  for (int k = 0; k <= 10; ++k) {
    const auto [tx, ty] = A.to_pixel(k / 10.0, k / 10.0);
    cairo().cairo_move_to(cr, std::round(tx) + 0.5, A.y1);
    cairo().cairo_line_to(cr, std::round(tx) + 0.5, A.y1 + font * 0.35);
    cairo().cairo_move_to(cr, A.x0, std::round(ty) + 0.5);
    cairo().cairo_line_to(cr, A.x0 - font * 0.35, std::round(ty) + 0.5);
    cairo().cairo_stroke(cr);
    if (dense || k % 2 == 0) {
      const std::string s = fmt::format("{:.1f}", k / 10.0);
      draw_text(cr, s, tx, A.y1 + font * 1.3, Align::center);
      draw_text(cr, s, A.x0 - font * 0.5, ty + font * 0.32, Align::right);
    }
  }
  set_font(cr, font);
  draw_text(cr, "Recall", (A.x0 + A.x1) / 2, A.y1 + font * 2.7, Align::center);
  cairo().cairo_save(cr);
  cairo().cairo_translate(cr, font * 1.2, (A.y0 + A.y1) / 2);
  cairo().cairo_rotate(cr, -std::numbers::pi / 2);
  draw_text(cr, "Precision", 0, 0, Align::center);
  cairo().cairo_restore(cr);
  if (!options.title.empty()) {
    set_font(cr, font * 1.2, true);
    draw_text(cr, fit_text(cr, options.title, options.width - 2 * font), (A.x0 + A.x1) / 2, font * 1.8, Align::center);
  }
}

// The curves, clipped to the plot area; points marked on short curves.
void draw_pr_curves(cairo_t* cr, const PlotArea& A, const std::vector<PrCurve>& curves, const PrOptions& options) {
  cairo().cairo_save(cr);
  cairo().cairo_rectangle(cr, A.x0 - options.line_width, A.y0 - options.line_width,
                          A.x1 - A.x0 + 2 * options.line_width, A.y1 - A.y0 + 2 * options.line_width);
  cairo().cairo_clip(cr);
  cairo().cairo_set_line_width(cr, options.line_width);
  cairo().cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo().cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (std::size_t k = 0; k < curves.size(); ++k) {
    set_color(cr, pr_curve_color(k));
    const auto& pts = curves[k].points;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const auto [x, y] = A.to_pixel(pts[i].first, pts[i].second);
      if (i == 0) cairo().cairo_move_to(cr, x, y);
      else cairo().cairo_line_to(cr, x, y);
    }
    if (pts.size() == 1) cairo().cairo_rel_line_to(cr, 0, 0);  // a dot (round cap)
    cairo().cairo_stroke(cr);
    if (pts.size() <= 24) {
      for (const auto& [r, p] : pts) {
        const auto [x, y] = A.to_pixel(r, p);
        cairo().cairo_arc(cr, x, y, options.line_width * 1.6, 0, 2 * std::numbers::pi);
        cairo().cairo_fill(cr);
      }
    }
  }
  cairo().cairo_restore(cr);
}

// The legend in the lower left of the plot, where PR curves seldom go.
void draw_pr_legend(cairo_t* cr, const PlotArea& A, const std::vector<PrCurve>& curves, const PrOptions& options) {
  const double font = options.font_size;
  set_font(cr, font * 0.9);
  double legend_w = 0;
  for (const PrCurve& c : curves) legend_w = std::max(legend_w, text_width(cr, c.label));
  legend_w = std::min(legend_w, (A.x1 - A.x0) * 0.6) + font * 3.2;
  const double row = font * 1.35;
  const double legend_h = row * curves.size() + font * 0.6;
  const double lx = A.x0 + font * 0.8;
  const double ly = std::max(A.y0 + font * 0.5, A.y1 - font * 0.8 - legend_h);
  cairo().cairo_rectangle(cr, lx, ly, legend_w, legend_h);
  cairo().cairo_set_source_rgba(cr, 1, 1, 1, 0.92);
  cairo().cairo_fill_preserve(cr);
  set_color(cr, {0.6, 0.6, 0.6});
  cairo().cairo_set_line_width(cr, 1.0);
  cairo().cairo_stroke(cr);
  for (std::size_t k = 0; k < curves.size(); ++k) {
    const double y = ly + font * 0.3 + row * (k + 0.5);
    if (y > A.y1) break;
    set_color(cr, pr_curve_color(k));
    cairo().cairo_set_line_width(cr, options.line_width);
    cairo().cairo_move_to(cr, lx + font * 0.5, y);
    cairo().cairo_line_to(cr, lx + font * 2.2, y);
    cairo().cairo_stroke(cr);
    set_color(cr, ink);
    draw_text(cr, fit_text(cr, curves[k].label, legend_w - font * 3.2), lx + font * 2.6, y + font * 0.32, Align::left);
  }
}

}  // namespace

Image render_pr(const std::vector<PrCurve>& curves, const PrOptions& options) {
  check_pr_input(curves, options);
  const PlotArea A = pr_plot_area(options);
  Canvas canvas = make_canvas(options.width, options.height, {1, 1, 1}, "render pr");
  cairo_t* cr = canvas.cr.get();
  draw_pr_grid(cr, A);
  draw_pr_axes(cr, A, options);
  draw_pr_curves(cr, A, curves, options);
  draw_pr_legend(cr, A, curves, options);
  return image_from_surface(canvas.surface.get());
}

}  // namespace topomatch
