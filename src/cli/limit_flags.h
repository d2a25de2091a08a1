#pragma once
// The --max-* options that set input_limits() (common/limits.h) for the whole
// run; each also reads an environment variable (TOPOMATCH_MAX_...).

#include <CLI/CLI.hpp>

namespace topomatch::cli {

/// Adds --max-input-size, --max-vertices, --max-triangles, --max-polygon,
/// --max-matrix and --max-build-memory to `app` (given before or, by
/// fallthrough, after the subcommand). Sizes take K, M, G suffixes (powers
/// of 1024); a value that does not parse is a usage error (exit 2).
void add_limit_flags(CLI::App& app);

}  // namespace topomatch::cli
