#pragma once
// Colour maps of the render layer (docs/rendering.md, "Colours").

#include <cstdint>

#include "render/image.h"

namespace topomatch {

/// The mu_n colour map: t = 0 (central parts, low mu_n) is red, t = 1 (tips,
/// high mu_n) is blue, as in the paper's Figures 1-4. The ramp is a straight
/// line in CIELAB through a light neutral middle, so equal steps in t look
/// like equal steps in colour. t is clamped to [0, 1].
Color scalar_color(double t);

/// Colour number `index` of the qualitative palette used for T-sets and
/// parts: hues spread by the golden angle at two lightness levels, never
/// grey, the same for the same index everywhere.
Color palette_color(std::uint32_t index);

/// Colour of an unmatched part (part id -1) in correspondence pictures.
inline constexpr Color unmatched_color{0.62, 0.62, 0.62};

/// Converts CIELAB (D65) to sRGB, clamped to [0, 1].
Color lab_to_srgb(double L, double a, double b);

}  // namespace topomatch
