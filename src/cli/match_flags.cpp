#include "cli/match_flags.h"

#include <cmath>
#include <map>
#include <string>

#include "cli/help_format.h"
#include "cli/options.h"

namespace topomatch::cli {

namespace {

template <class T>
void bind_match(PresetBinding& b, CLI::Option* opt, T& field, T MatchOptions::*member) {
  b.appliers.push_back([opt, &field, member](const Configuration& c) {
    if (opt->count() == 0) field = c.match.*member;
  });
}

}  // namespace

void add_match_flags(CLI::App& cmd, MatchOptions& options) {
  PresetBinding& b = preset_binding(cmd);
  const MatchOptions d = preset_configuration(default_preset).match;
  options.w = d.w;
  options.boundary_sets = d.boundary_sets;
  options.matched_adjacency = d.matched_adjacency;
  options.matched_presence = d.matched_presence;
  options.max_exhaustive_set = d.max_exhaustive_set;
  options.label_rule = d.label_rule;
  options.unpack_removed = d.unpack_removed;
  options.bin_weight = d.bin_weight;
  options.drift_credit = d.drift_credit;
  options.drift_reach = d.drift_reach;
  options.drift_wide_from = d.drift_wide_from;
  options.drift_either_edge = d.drift_either_edge;
  auto* o = cmd.add_option("-w,--weight", options.w, "Weight w of area against length in sim (section 5.4)")
                ->check(in_range(0.0, 1.0))
                ->capture_default_str();
  bind_match(b, o, options.w, &MatchOptions::w);
  o = cmd.add_flag("!--no-boundary-sets", options.boundary_sets, "Disable matching at range boundaries (section 5.5)");
  bind_match(b, o, options.boundary_sets, &MatchOptions::boundary_sets);
  o = cmd.add_flag("--matched-adjacency,!--no-matched-adjacency", options.matched_adjacency,
                   "Let mat() also compare already matched neighbours (not in the paper; docs/matching.md)");
  bind_match(b, o, options.matched_adjacency, &MatchOptions::matched_adjacency);
  o = cmd.add_flag("--matched-presence,!--no-matched-presence", options.matched_presence,
                   "With matched adjacency: a matched pair next to both nodes costs nothing, only pairs next to one "
                   "count (docs/matching.md section 10)");
  bind_match(b, o, options.matched_presence, &MatchOptions::matched_presence);
  o = cmd.add_option("--max-exhaustive-set", options.max_exhaustive_set,
                     "Boundary sets (section 5.5): every subset of up to this many candidates next to one node is "
                     "tried, only the largest-first prefixes of more")
          ->check(in_range(2u, 16u))
          ->capture_default_str();
  bind_match(b, o, options.max_exhaustive_set, &MatchOptions::max_exhaustive_set);
  std::map<std::string, LabelRule> rules;
  for (LabelRule r :
       {LabelRule::every_path, LabelRule::in_nlist, LabelRule::one_step, LabelRule::prefer, LabelRule::none})
    rules[label_rule_name(r)] = r;
  o = cmd.add_option("--labels", options.label_rule,
                     "Rule 2 of section 5.2, MLIST labels: every_path (the paper, widest reading), in_nlist, "
                     "one_step, prefer (a preference, not a veto) or none")
          ->transform(CLI::CheckedTransformer(rules, CLI::ignore_case).description(""));
  bind_match(b, o, options.label_rule, &MatchOptions::label_rule);
  o = cmd.add_flag("--unpack-removed", options.unpack_removed,
                   "A node without a candidate still unpacks its children (not in the paper; docs/matching.md)");
  bind_match(b, o, options.unpack_removed, &MatchOptions::unpack_removed);
  o = cmd.add_option("--bin-weight", options.bin_weight,
                     "Share of the area term that compares curvature area bins (MRGs built with --area-bins)")
          ->check(in_range(0.0, 1.0))
          ->capture_default_str();
  bind_match(b, o, options.bin_weight, &MatchOptions::bin_weight);
  o = cmd.add_flag("--drift-credit,!--no-drift-credit", options.drift_credit,
                   "Count attribute that crossed a range boundary between two matched pairs as matched (not in the "
                   "paper; docs/matching.md section 14)");
  bind_match(b, o, options.drift_credit, &MatchOptions::drift_credit);
  o = cmd.add_option("--drift-reach", options.drift_reach,
                     "With the drift credit: how far in mu_n attribute may have drifted; only attribute that near a "
                     "range boundary counts as crossed (1: no cap; docs/matching.md section 14)")
          ->check(in_range(std::nextafter(0.0, 1.0), 1.0))
          ->capture_default_str();
  bind_match(b, o, options.drift_reach, &MatchOptions::drift_reach);
  o = cmd.add_option("--drift-wide-from", options.drift_wide_from,
                     "With the drift credit: from this level on, attribute may also have crossed two range "
                     "boundaries (16: never; docs/matching.md section 14)")
          ->check(in_range(0u, max_rnum))
          ->capture_default_str();
  bind_match(b, o, options.drift_wide_from, &MatchOptions::drift_wide_from);
  o = cmd.add_flag("--drift-either-edge,!--no-drift-either-edge", options.drift_either_edge,
                   "With the drift credit: a boundary counts when an R-edge joins the two pairs in either MRG, not "
                   "only in both (docs/matching.md section 14)");
  bind_match(b, o, options.drift_either_edge, &MatchOptions::drift_either_edge);
}

}  // namespace topomatch::cli
