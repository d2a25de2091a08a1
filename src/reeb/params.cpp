#include "reeb/params.h"

#include <fmt/format.h>

#include <cmath>
#include <type_traits>

#include "common/error.h"

namespace topomatch {

void check_mrg_params(const MrgParams& params) {
  for_each_param(params, [&](const ParamSpec& spec, const auto& field) {
    using T = std::decay_t<decltype(field)>;
    if constexpr (!std::is_same_v<T, bool>) {
      if (&field == static_cast<const void*>(&params.resample_factor) && !params.resample) return;
      const double v = static_cast<double>(field);
      if (!std::isfinite(v) || v < spec.min || v > spec.max)
        throw InputError(fmt::format("{} = {} outside [{}, {}]", spec.json, field, spec.min, spec.max));
    }
  });
}

}  // namespace topomatch
