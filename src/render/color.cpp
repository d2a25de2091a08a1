#include "render/color.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace topomatch {

Color lab_to_srgb(double L, double a, double b) {
  const double fy = (L + 16.0) / 116.0;
  const double fx = fy + a / 500.0;
  const double fz = fy - b / 200.0;
  constexpr double delta = 6.0 / 29.0;
  auto finv = [](double t) { return t > delta ? t * t * t : 3.0 * delta * delta * (t - 4.0 / 29.0); };
  const double X = 0.95047 * finv(fx), Y = finv(fy), Z = 1.08883 * finv(fz);
  const double lr = 3.2406 * X - 1.5372 * Y - 0.4986 * Z;
  const double lg = -0.9689 * X + 1.8758 * Y + 0.0415 * Z;
  const double lb = 0.0557 * X - 0.2040 * Y + 1.0570 * Z;
  auto gamma = [](double c) {
    c = std::clamp(c, 0.0, 1.0);
    return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
  };
  return {gamma(lr), gamma(lg), gamma(lb)};
}

Color scalar_color(double t) {
  if (!(t >= 0)) t = 0;  // also maps NaN to the low end
  t = std::min(t, 1.0);
  // Three CIELAB stops: red, a light neutral, blue (docs/rendering.md).
  struct Lab {
    double L, a, b;
  };
  constexpr Lab low{50, 66, 48}, mid{90, 0, 2}, high{44, 18, -66};
  const Lab& p = t < 0.5 ? low : mid;
  const Lab& q = t < 0.5 ? mid : high;
  const double s = t < 0.5 ? t * 2 : (t - 0.5) * 2;
  return lab_to_srgb(p.L + (q.L - p.L) * s, p.a + (q.a - p.a) * s, p.b + (q.b - p.b) * s);
}

Color palette_color(std::uint32_t index) {
  constexpr double golden_angle = 137.50776405003785;
  const double hue = (25.0 + golden_angle * index) * std::numbers::pi / 180.0;
  const double L = index % 2 == 0 ? 64.0 : 76.0;
  const double C = 52.0;
  return lab_to_srgb(L, C * std::cos(hue), C * std::sin(hue));
}

}  // namespace topomatch
