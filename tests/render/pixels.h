#pragma once
// Pixel statistics shared by the render tests.

#include <cmath>
#include <cstdlib>

#include "render/image.h"

namespace topomatch::testing {

inline bool near_color(Rgba p, Color c, int tolerance) {
  const Rgba q = to_rgba(c);
  return std::abs(p.r - q.r) <= tolerance && std::abs(p.g - q.g) <= tolerance && std::abs(p.b - q.b) <= tolerance;
}

/// Fraction of pixels that differ from `background` by more than 8 in some channel.
inline double covered_fraction(const Image& image, Color background) {
  std::size_t covered = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) covered += !near_color(image.at(x, y), background, 8);
  }
  return static_cast<double>(covered) / (static_cast<double>(image.width) * image.height);
}

/// Chromaticity (r, g, b) / (r + g + b): the same for one surface colour
/// under any amount of diffuse light.
inline std::array<double, 3> chromaticity(double r, double g, double b) {
  const double s = r + g + b;
  if (s <= 0) return {1.0 / 3, 1.0 / 3, 1.0 / 3};
  return {r / s, g / s, b / s};
}
inline std::array<double, 3> chromaticity(Rgba p) { return chromaticity(p.r, p.g, p.b); }
inline std::array<double, 3> chromaticity(Color c) { return chromaticity(c.r, c.g, c.b); }

inline double chroma_distance(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

}  // namespace topomatch::testing
