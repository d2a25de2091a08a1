#pragma once
// Named configurations: every parameter of MRG construction and of matching
// in one value, so that a result can say what made it. "paper" is the
// paper's configuration exactly (sections 4-6); "topomatch", the front ends'
// default, is the best configuration measured (docs/matching.md, "Presets").

#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "match/match.h"
#include "reeb/pipeline.h"

namespace topomatch {

struct Configuration {
  std::string preset;  ///< the preset it started from
  PipelineOptions pipeline;
  MatchOptions match;
};

/// The name of the front ends' default preset.
inline constexpr std::string_view default_preset = "topomatch";

/// The names of all presets, the default first.
std::vector<std::string> preset_names();

/// The configuration of a preset: "paper" gives PipelineOptions{} and
/// MatchOptions{}; "topomatch" closes holes of up to 5 % of the area
/// (fill_holes), builds 6 levels instead of 7 (rnum 6) and adds 7
/// curvature area bins (section 7) compared
/// with bin weight 0.5, matched adjacency (by presence: matched_presence),
/// boundary sets exhaustive up to 6 candidates, no MLIST rule and the drift credit
/// with a reach of 1/64 of mu_n, across two ranges at the finest level (6;
/// drift_wide_from). Throws InputError naming the presets
/// for an unknown name.
Configuration preset_configuration(std::string_view name);

/// The name of a rule-2 reading as written in JSON and on the command line
/// ("every_path", ...), and its inverse (InputError for an unknown name).
const char* label_rule_name(LabelRule rule);
LabelRule parse_label_rule(std::string_view name);

/// {"w", "boundary_sets", "max_exhaustive_set", "matched_adjacency", "matched_presence",
/// "label_rule", "unpack_removed", "bin_weight", "drift_credit", "drift_reach",
/// "drift_wide_from", "drift_either_edge"}.
nlohmann::ordered_json match_options_to_json(const MatchOptions& options);

/// The inverse of match_options_to_json for the keys `j` holds (an object;
/// any subset of those keys, with the same JSON types): `base` with them
/// applied. Front ends that take matching options by name (an HTTP service's
/// parameters) use it. Throws InputError for a key that is not an option, a
/// value of the wrong type, or one outside its range (w and bin_weight in
/// [0, 1], max_exhaustive_set in [2, 16], drift_wide_from an integer in
/// [0, max_rnum], label_rule a known name).
MatchOptions match_options_from_json(const nlohmann::json& j, MatchOptions base);

/// {"preset", "mrg": mrg_params_to_json(mrg_params(pipeline)), "match":
/// match_options_to_json(match)}: what every JSON result records.
nlohmann::ordered_json configuration_to_json(const Configuration& configuration);

}  // namespace topomatch
