#pragma once
// Internal helpers shared by the render layer's .cpp files: RAII for cairo
// objects, Image <-> cairo surface conversion, text placement. Every cairo
// call goes through the table of render/cairo_api.h (loaded on first use).

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "render/cairo_api.h"
#include "render/image.h"

namespace topomatch {

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo().cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo().cairo_destroy(c); }
};
using SurfacePtr = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using ContextPtr = std::unique_ptr<cairo_t, ContextDeleter>;

/// An ARGB32 surface holding a copy of `image`.
SurfacePtr surface_from_image(const Image& image);

/// A copy of an ARGB32 or RGB24 image surface (flushed first).
Image image_from_surface(cairo_surface_t* surface);

/// A fresh ARGB32 surface of the given size filled with `background`, and a
/// context on it. Throws InputError on a bad size.
struct Canvas {
  SurfacePtr surface;
  ContextPtr cr;
};
Canvas make_canvas(int width, int height, Color background, const char* what);

/// Draws `image` with its top-left corner at (x, y).
void paint_image(cairo_t* cr, const Image& image, double x, double y);

void set_color(cairo_t* cr, Color c);

/// A vertical colour bar: the rectangle (x, y, w, h) filled in one-pixel
/// rows with color_at(t), t = 0 at the bottom to 1 at the top, then framed in
/// grey. Used by the similarity matrix's legend and the mu picture's.
void draw_vertical_ramp(cairo_t* cr, double x, double y, double w, double h,
                        const std::function<Color(double)>& color_at);

enum class Align { left, center, right };

/// Selects the sans-serif face at `size` pixels.
void set_font(cairo_t* cr, double size, bool bold = false);

/// Width in pixels of `text` in the current font.
double text_width(cairo_t* cr, const std::string& text);

/// Draws one line of text whose baseline starts at (x, y) (left), is centred
/// on x (center) or ends at x (right), in the current font and source.
void draw_text(cairo_t* cr, const std::string& text, double x, double y, Align align);

/// Splits text on '\n'.
std::vector<std::string> split_lines(const std::string& text);

/// `text` shortened with "..." so that it is at most max_width pixels wide.
std::string fit_text(cairo_t* cr, const std::string& text, double max_width);

}  // namespace topomatch
