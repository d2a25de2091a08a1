#pragma once
// The table of MRG construction parameters (MrgParams): for each, its
// command-line flag, its JSON key (the "params" object of MRG files and
// `info --json`), its accepted range and its help text. The default is the
// member initializer in MrgParams, the one place for it. Front ends (the
// CLI's flags, an HTTP service's or a Python module's keyword arguments)
// iterate this table instead of listing the parameters again.

#include <string>
#include <string_view>
#include <type_traits>

#include "reeb/mrg.h"

namespace topomatch {

/// One MRG construction parameter.
struct ParamSpec {
  /// Command-line flag; for a boolean, the flag that turns it off ("--no-resample").
  std::string_view flag;
  std::string_view json;  ///< key in the JSON "params" object (reeb/mrg_io.h)
  double min = 0;         ///< accepted values [min, max]; booleans 0 and 1; unused for text parameters
  double max = 1;
  std::string_view help;
};

/// Calls f(spec, field) for every field of `params` (an MrgParams or a
/// PipelineOptions, const or not), in declaration order.
template <class Params, class F>
void for_each_param(Params& p, F&& f) {
  f(ParamSpec{"--rnum", "rnum", 1, max_rnum, "Resolution number: levels of the MRG, 2^(rnum-1) finest ranges"}, p.rnum);
  f(ParamSpec{"--base-radius", "base_radius_factor", 1e-6, 1.0, "Base vertex radius factor f: r = sqrt(f * area)"},
    p.base_radius_factor);
  f(ParamSpec{"--no-resample", "resample", 0, 1, "Do not split edges longer than p"}, p.resample);
  f(ParamSpec{"--resample-factor", "resample_factor", 0.01, 100.0, "Resampling threshold p = factor * r"},
    p.resample_factor);
  f(ParamSpec{"--no-shortcuts", "shortcut_edges", 0, 1, "Do not add short-cut edges (Figure 6)"}, p.shortcut_edges);
  f(ParamSpec{"--denoise", "denoise", 0.0, 10.0,
              "Denoise before resampling (not in the paper): curvature flow with length scale X * r; 0 = off"},
    p.denoise);
  f(ParamSpec{"--fill-holes", "fill_holes", 0.0, 1.0,
              "Close holes whose patch has at most X of the surface area before geodesics (not in the paper); 0 = "
              "off"},
    p.fill_holes);
  f(ParamSpec{"--area-bins", "area_bins", 0, max_area_bins,
              "Split each R-node's area by this many octaves of mean curvature (section 7; 0 = off, the paper)"},
    p.area_bins);
  f(ParamSpec{"--scalar-function", "scalar_function", 0, 0,
              "Function whose Reeb graph is built (section 7): mu (the paper's, pose-invariant) or height "
              "(along --height-axis: terrain, upright scans)"},
    p.scalar_function);
  f(ParamSpec{"--height-axis", "height_axis", 0, 0,
              "Axis of --scalar-function height: x, y, z or a direction X,Y,Z (normalised)"},
    p.height_axis);
}

/// The parameters given as text on command lines and as JSON strings or
/// arrays rather than numbers: the scalar function ("mu", "height") and the
/// height axis ("x", "y", "z" or "X,Y,Z"; in JSON an array of 3 numbers).
template <class T>
inline constexpr bool is_text_param = std::is_same_v<T, ScalarFunction> || std::is_same_v<T, Direction>;

/// Text form of a text parameter: the scalar function's name; the axis as
/// "x", "y" or "z" when it is one, else "X,Y,Z" (shortest round-trip digits).
std::string param_to_text(ScalarFunction f);
std::string param_to_text(const Direction& axis);

/// Parses the text form. Throws InputError naming the text and what is
/// accepted: a name other than mu and height; an axis that is not x, y, z or
/// three finite numbers separated by commas, or has length 0. A direction is
/// normalised to length 1.
void param_from_text(std::string_view text, ScalarFunction& out);
void param_from_text(std::string_view text, Direction& out);

/// "<json key> <a> vs <b>" for the first parameter in which `a` and `b`
/// differ (text forms for text parameters), "" if they are equal. For the
/// messages that refuse to compare MRGs or mix them in a database.
std::string first_param_difference(const MrgParams& a, const MrgParams& b);

/// Sets the field of `dst` whose JSON key is `json` to that field of `src`
/// (both MrgParams or PipelineOptions); other fields are left alone. For
/// front ends that start from a preset and override what the user gave.
template <class Params>
void copy_param(Params& dst, const Params& src, std::string_view json) {
  for_each_param(dst, [&](const ParamSpec& spec, auto& field) {
    if (spec.json != json) return;
    using T = std::decay_t<decltype(field)>;
    for_each_param(src, [&](const ParamSpec& from, const auto& value) {
      if constexpr (std::is_same_v<std::decay_t<decltype(value)>, T>)
        if (from.json == json) field = value;
    });
  });
}

/// Throws InputError("<json key> = <value> outside [min, max]") for the first
/// parameter outside its range (or not finite). resample_factor is checked
/// only when resampling is on (it is recorded as 0 otherwise); the scalar
/// function must be one this build knows and the height axis a unit vector
/// (|length - 1| <= 1e-9).
void check_mrg_params(const MrgParams& params);

}  // namespace topomatch
