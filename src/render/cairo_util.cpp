#include "render/cairo_util.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"

namespace topomatch {

SurfacePtr surface_from_image(const Image& image) {
  SurfacePtr surface(cairo().cairo_image_surface_create(CAIRO_FORMAT_ARGB32, image.width, image.height));
  cairo().cairo_surface_flush(surface.get());
  unsigned char* data = cairo().cairo_image_surface_get_data(surface.get());
  const int stride = cairo().cairo_image_surface_get_stride(surface.get());
  for (int y = 0; y < image.height; ++y) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < image.width; ++x) {
      const Rgba c = image.at(x, y);
      // cairo stores premultiplied ARGB in native-endian 32-bit words.
      auto pm = [&](std::uint8_t v) { return static_cast<std::uint32_t>((v * c.a + 127) / 255); };
      row[x] = (static_cast<std::uint32_t>(c.a) << 24) | (pm(c.r) << 16) | (pm(c.g) << 8) | pm(c.b);
    }
  }
  cairo().cairo_surface_mark_dirty(surface.get());
  return surface;
}

Image image_from_surface(cairo_surface_t* surface) {
  cairo().cairo_surface_flush(surface);
  const bool has_alpha = cairo().cairo_image_surface_get_format(surface) == CAIRO_FORMAT_ARGB32;
  Image image;
  image.width = cairo().cairo_image_surface_get_width(surface);
  image.height = cairo().cairo_image_surface_get_height(surface);
  image.pixels.resize(static_cast<std::size_t>(image.width) * image.height * 4);
  const unsigned char* data = cairo().cairo_image_surface_get_data(surface);
  const int stride = cairo().cairo_image_surface_get_stride(surface);
  for (int y = 0; y < image.height; ++y) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < image.width; ++x) {
      const std::uint32_t p = row[x];
      const std::uint32_t a = has_alpha ? p >> 24 : 255;
      auto un = [&](std::uint32_t v) {
        return static_cast<std::uint8_t>(a == 0 ? 0 : std::min<std::uint32_t>(255, (v * 255 + a / 2) / a));
      };
      image.set(x, y, {un((p >> 16) & 0xff), un((p >> 8) & 0xff), un(p & 0xff), static_cast<std::uint8_t>(a)});
    }
  }
  return image;
}

Canvas make_canvas(int width, int height, Color background, const char* what) {
  check_image_size(width, height, what);
  Canvas canvas;
  canvas.surface.reset(cairo().cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height));
  if (cairo().cairo_surface_status(canvas.surface.get()) != CAIRO_STATUS_SUCCESS) {
    throw InputError(std::string(what) + ": cannot allocate the image");
  }
  canvas.cr.reset(cairo().cairo_create(canvas.surface.get()));
  set_color(canvas.cr.get(), background);
  cairo().cairo_paint(canvas.cr.get());
  return canvas;
}

void paint_image(cairo_t* cr, const Image& image, double x, double y) {
  SurfacePtr s = surface_from_image(image);
  cairo().cairo_save(cr);
  cairo().cairo_set_source_surface(cr, s.get(), x, y);
  cairo().cairo_paint(cr);
  cairo().cairo_restore(cr);
}

void set_color(cairo_t* cr, Color c) { cairo().cairo_set_source_rgb(cr, c.r, c.g, c.b); }

void draw_vertical_ramp(cairo_t* cr, double x, double y, double w, double h,
                        const std::function<Color(double)>& color_at) {
  const int steps = std::max(2, static_cast<int>(h));
  cairo().cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
  for (int s = 0; s < steps; ++s) {
    set_color(cr, color_at((s + 0.5) / steps));
    const double y_top = y + h * (steps - s - 1) / steps;
    cairo().cairo_rectangle(cr, x, std::floor(y_top), w, std::ceil(h / steps) + 1);
    cairo().cairo_fill(cr);
  }
  cairo().cairo_set_antialias(cr, CAIRO_ANTIALIAS_DEFAULT);
  cairo().cairo_set_line_width(cr, 1.0);
  set_color(cr, {0.35, 0.35, 0.35});
  cairo().cairo_rectangle(cr, x - 0.5, y - 0.5, w + 1, h + 1);
  cairo().cairo_stroke(cr);
}

void set_font(cairo_t* cr, double size, bool bold) {
  cairo().cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                                 bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo().cairo_set_font_size(cr, size);
}

double text_width(cairo_t* cr, const std::string& text) {
  cairo_text_extents_t e;
  cairo().cairo_text_extents(cr, text.c_str(), &e);
  return e.x_advance;
}

void draw_text(cairo_t* cr, const std::string& text, double x, double y, Align align) {
  const double w = text_width(cr, text);
  const double x0 = align == Align::left ? x : align == Align::center ? x - w / 2 : x - w;
  cairo().cairo_move_to(cr, x0, y);
  cairo().cairo_show_text(cr, text.c_str());
  cairo().cairo_new_path(cr);
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (true) {
    const std::size_t nl = text.find('\n', start);
    lines.push_back(text.substr(start, nl == std::string::npos ? std::string::npos : nl - start));
    if (nl == std::string::npos) break;
    start = nl + 1;
  }
  return lines;
}

std::string fit_text(cairo_t* cr, const std::string& text, double max_width) {
  if (text_width(cr, text) <= max_width) return text;
  std::string s = text;
  while (!s.empty()) {
    s.pop_back();
    // Do not cut a UTF-8 sequence in half.
    while (!s.empty() && (static_cast<unsigned char>(s.back()) & 0xC0) == 0x80) s.pop_back();
    if (!s.empty() && (static_cast<unsigned char>(s.back()) & 0x80)) s.pop_back();
    if (text_width(cr, s + "...") <= max_width) return s + "...";
  }
  return "";
}

}  // namespace topomatch
