// Options from settings keyed by JSON names (the Python module's keyword
// arguments, an HTTP service's request fields).

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <type_traits>

#include "api/json.h"
#include "common/error.h"

namespace topomatch::api {

namespace {

template <class T>
T setting_value(const nlohmann::json& value, const std::string& key, const std::string& what, double min, double max) {
  if constexpr (is_text_param<T>) {
    if (!value.is_string()) throw InputError(fmt::format("{}: {} must be a string", what, key));
    T out{};
    try {
      param_from_text(value.get<std::string>(), out);
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}: {}", what, e.what()));
    }
    return out;
  } else if constexpr (std::is_same_v<T, bool>) {
    if (!value.is_boolean()) throw InputError(fmt::format("{}: {} must be true or false", what, key));
    return value.get<bool>();
  } else if constexpr (std::is_integral_v<T>) {
    if (!value.is_number_integer() || value.get<double>() < min || value.get<double>() > max)
      throw InputError(fmt::format("{}: {} must be an integer in [{}, {}]", what, key, min, max));
    return static_cast<T>(value.get<std::int64_t>());
  } else {
    if (!value.is_number() || !std::isfinite(value.get<double>()) || value.get<double>() < min ||
        value.get<double>() > max)
      throw InputError(fmt::format("{}: {} must be a number in [{}, {}]", what, key, min, max));
    return value.get<double>();
  }
}

// Sets the field named `key` of the configuration; false if no field has that name.
bool set_setting(Configuration& c, const std::string& key, const nlohmann::json& value, const std::string& what) {
  bool found = false;
  for_each_param(c.pipeline, [&](const ParamSpec& spec, auto& field) {
    if (spec.json != key) return;
    field = setting_value<std::decay_t<decltype(field)>>(value, key, what, spec.min, spec.max);
    found = true;
  });
  if (found) return true;
  MatchOptions& m = c.match;
  if (key == "w") m.w = setting_value<double>(value, key, what, 0, 1);
  else if (key == "bin_weight") m.bin_weight = setting_value<double>(value, key, what, 0, 1);
  else if (key == "drift_reach") {
    m.drift_reach = setting_value<double>(value, key, what, 0, 1);
    if (m.drift_reach == 0) throw InputError(fmt::format("{}: drift_reach must be a number in (0, 1]", what));
  } else if (key == "boundary_sets") m.boundary_sets = setting_value<bool>(value, key, what, 0, 1);
  else if (key == "matched_adjacency") m.matched_adjacency = setting_value<bool>(value, key, what, 0, 1);
  else if (key == "matched_presence") m.matched_presence = setting_value<bool>(value, key, what, 0, 1);
  else if (key == "unpack_removed") m.unpack_removed = setting_value<bool>(value, key, what, 0, 1);
  else if (key == "drift_credit") m.drift_credit = setting_value<bool>(value, key, what, 0, 1);
  else if (key == "drift_either_edge") m.drift_either_edge = setting_value<bool>(value, key, what, 0, 1);
  else if (key == "drift_wide_from") m.drift_wide_from = setting_value<std::uint32_t>(value, key, what, 0, max_rnum);
  else if (key == "max_exhaustive_set") m.max_exhaustive_set = setting_value<std::uint32_t>(value, key, what, 2, 16);
  else if (key == "max_resampled_vertices")
    c.pipeline.max_resampled_vertices = setting_value<std::size_t>(value, key, what, 1, 4e9);
  else if (key == "label_rule") {
    if (!value.is_string()) throw InputError(fmt::format("{}: label_rule must be a string", what));
    try {
      m.label_rule = parse_label_rule(value.get<std::string>());
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}: {}", what, e.what()));
    }
  } else return false;
  return true;
}

}  // namespace

std::vector<std::string> setting_names() {
  std::vector<std::string> names{"preset"};
  PipelineOptions p;
  for_each_param(p, [&](const ParamSpec& spec, const auto&) { names.emplace_back(spec.json); });
  names.emplace_back("max_resampled_vertices");
  const nlohmann::ordered_json match = match_options_to_json(MatchOptions{});  // items() refers to it
  for (const auto& [key, value] : match.items()) names.push_back(key);
  return names;
}

Configuration configuration_from_json(const nlohmann::json& settings, const std::string& what) {
  if (!settings.is_object() && !settings.is_null())
    throw InputError(fmt::format("{}: expected an object of settings", what));
  std::string preset(default_preset);
  if (settings.contains("preset")) {
    if (!settings["preset"].is_string()) throw InputError(fmt::format("{}: preset must be a string", what));
    preset = settings["preset"].get<std::string>();
  }
  Configuration c;
  try {
    c = preset_configuration(preset);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", what, e.what()));
  }
  if (settings.is_null()) return c;
  for (const auto& [key, value] : settings.items()) {
    if (key == "preset") continue;
    if (!set_setting(c, key, value, what))
      throw InputError(
          fmt::format("{}: unknown setting '{}' (known: {})", what, key, fmt::join(setting_names(), ", ")));
  }
  return c;
}

nlohmann::json settings_json(const Configuration& configuration) {
  nlohmann::json out = {{"preset", configuration.preset}};
  for_each_param(configuration.pipeline, [&](const ParamSpec& spec, const auto& field) {
    if constexpr (is_text_param<std::decay_t<decltype(field)>>) out[std::string(spec.json)] = param_to_text(field);
    else out[std::string(spec.json)] = field;
  });
  out["max_resampled_vertices"] = configuration.pipeline.max_resampled_vertices;
  const nlohmann::ordered_json match = match_options_to_json(configuration.match);  // items() refers to it
  for (const auto& [key, value] : match.items()) out[key] = value;
  return out;
}

}  // namespace topomatch::api
