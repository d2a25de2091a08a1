#include "db/preset.h"

#include <array>
#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "common/error.h"
#include "reeb/mrg_io.h"

namespace topomatch {

namespace {

constexpr std::array<std::pair<LabelRule, const char*>, 5> k_label_rules{{{LabelRule::every_path, "every_path"},
                                                                          {LabelRule::in_nlist, "in_nlist"},
                                                                          {LabelRule::one_step, "one_step"},
                                                                          {LabelRule::prefer, "prefer"},
                                                                          {LabelRule::none, "none"}}};

std::string known_keys() {
  std::string out;
  const nlohmann::ordered_json keys = match_options_to_json(MatchOptions{});  // items() refers to it
  for (const auto& item : keys.items()) out += (out.empty() ? "" : ", ") + item.key();
  return out;
}

}  // namespace

std::vector<std::string> preset_names() { return {std::string(default_preset), "paper"}; }

Configuration preset_configuration(std::string_view name) {
  Configuration c;
  c.preset = std::string(name);
  if (name == "paper") return c;
  if (name == default_preset) {
    c.pipeline.rnum = 6;  // 32 finest ranges: measured better on both collections (docs/matching.md section 13)
    c.pipeline.fill_holes = 0.05;  // holes whose patch is up to 5 % of the area (docs/preprocessing.md)
    c.pipeline.area_bins = 7;
    c.match.bin_weight = 0.5;
    c.match.matched_adjacency = true;
    c.match.matched_presence = true;  // with max_exhaustive_set 6: docs/matching.md section 10
    c.match.max_exhaustive_set = 6;   // a torso with head and four limbs, a bird's body with six branches
    c.match.label_rule = LabelRule::none;
    c.match.drift_credit = true;
    c.match.drift_reach = 1.0 / 64;  // half a finest range at rnum 6 (docs/matching.md section 14)
    return c;
  }
  throw InputError(fmt::format("unknown preset '{}' (known: {})", name, fmt::join(preset_names(), ", ")));
}

const char* label_rule_name(LabelRule rule) {
  for (const auto& [r, name] : k_label_rules)
    if (r == rule) return name;
  return "unknown";
}

LabelRule parse_label_rule(std::string_view name) {
  for (const auto& [r, n] : k_label_rules)
    if (name == n) return r;
  throw InputError(fmt::format("unknown label rule '{}' (known: every_path, in_nlist, one_step, prefer, none)", name));
}

nlohmann::ordered_json match_options_to_json(const MatchOptions& o) {
  return {{"w", o.w},
          {"boundary_sets", o.boundary_sets},
          {"max_exhaustive_set", o.max_exhaustive_set},
          {"matched_adjacency", o.matched_adjacency},
          {"matched_presence", o.matched_presence},
          {"label_rule", label_rule_name(o.label_rule)},
          {"unpack_removed", o.unpack_removed},
          {"bin_weight", o.bin_weight},
          {"drift_credit", o.drift_credit},
          {"drift_reach", o.drift_reach},
          {"drift_wide_from", o.drift_wide_from},
          {"drift_either_edge", o.drift_either_edge}};
}

namespace {

double number_in(const nlohmann::json& v, const std::string& key, double lo, double hi) {
  if (!v.is_number()) throw InputError(fmt::format("matching option '{}' must be a number", key));
  const double x = v.get<double>();
  if (!(x >= lo && x <= hi)) throw InputError(fmt::format("matching option {} = {} outside [{}, {}]", key, x, lo, hi));
  return x;
}

bool boolean(const nlohmann::json& v, const std::string& key) {
  if (!v.is_boolean()) throw InputError(fmt::format("matching option '{}' must be true or false", key));
  return v.get<bool>();
}

}  // namespace

MatchOptions match_options_from_json(const nlohmann::json& j, MatchOptions o) {
  if (!j.is_object()) throw InputError("matching options must be a JSON object");
  for (const auto& [key, v] : j.items()) {
    if (key == "w") o.w = number_in(v, key, 0, 1);
    else if (key == "boundary_sets") o.boundary_sets = boolean(v, key);
    else if (key == "max_exhaustive_set") {
      if (!v.is_number_integer()) throw InputError("matching option 'max_exhaustive_set' must be an integer");
      o.max_exhaustive_set = static_cast<std::uint32_t>(number_in(v, key, 2, 16));
    } else if (key == "matched_adjacency") o.matched_adjacency = boolean(v, key);
    else if (key == "matched_presence") o.matched_presence = boolean(v, key);
    else if (key == "label_rule") {
      if (!v.is_string()) throw InputError("matching option 'label_rule' must be a string");
      o.label_rule = parse_label_rule(v.get<std::string>());
    } else if (key == "unpack_removed") o.unpack_removed = boolean(v, key);
    else if (key == "bin_weight") o.bin_weight = number_in(v, key, 0, 1);
    else if (key == "drift_credit") o.drift_credit = boolean(v, key);
    else if (key == "drift_reach") {
      o.drift_reach = number_in(v, key, 0, 1);
      if (o.drift_reach == 0) throw InputError("matching option drift_reach = 0 outside (0, 1]");
    } else if (key == "drift_wide_from") {
      if (!v.is_number_integer()) throw InputError("matching option 'drift_wide_from' must be an integer");
      o.drift_wide_from = static_cast<std::uint32_t>(number_in(v, key, 0, max_rnum));
    } else if (key == "drift_either_edge") o.drift_either_edge = boolean(v, key);
    else throw InputError(fmt::format("'{}' is not a matching option (known: {})", key, known_keys()));
  }
  return o;
}

nlohmann::ordered_json configuration_to_json(const Configuration& c) {
  return {{"preset", c.preset},
          {"mrg", mrg_params_to_json(mrg_params(c.pipeline))},
          {"match", match_options_to_json(c.match)}};
}

}  // namespace topomatch
