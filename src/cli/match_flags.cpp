#include "cli/match_flags.h"

namespace topomatch::cli {

void add_match_flags(CLI::App& cmd, MatchOptions& options) {
  cmd.add_option("-w,--weight", options.w, "Weight w of area against length in sim (section 5.4)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd.add_flag("!--no-boundary-sets", options.boundary_sets, "Disable matching at range boundaries (section 5.5)");
  cmd.add_flag("--matched-adjacency", options.matched_adjacency,
               "Let mat() also compare already matched neighbours (not in the paper; docs/matching.md)");
}

}  // namespace topomatch::cli
