#pragma once
// The matcher's flags (section 5 parameters and the options beyond the paper),
// shared by every subcommand that matches MRGs.

#include <CLI/CLI.hpp>

#include "match/match.h"

namespace topomatch::cli {

/// -w/--weight, --no-boundary-sets, --matched-adjacency; defaults are the
/// paper's (MatchOptions{}).
void add_match_flags(CLI::App& cmd, MatchOptions& options);

}  // namespace topomatch::cli
