#pragma once
// Command-line pieces several subcommands share: the pipeline's and the
// descriptor's flags, progress on a terminal.

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstddef>
#include <string>

#include "reeb/pipeline.h"

namespace topomatch::cli {

/// Adds --rnum, --base-radius, --no-resample, --resample-factor, --no-shortcuts,
/// --denoise, each defaulting to the paper's values held in `options`.
void add_pipeline_flags(CLI::App& cmd, PipelineOptions& options);

/// Adds --descriptor mrg|d2 (default: the value held in `descriptor`).
void add_descriptor_flag(CLI::App& cmd, std::string& descriptor, const std::string& help);

/// Prints "done/total, rate, time left" on stderr, only when stderr is a terminal.
class Progress {
public:
  Progress(std::string label, std::size_t total);
  void update(std::size_t done);
  void update(std::size_t done, std::size_t total);
  void finish();

private:
  std::string label_;
  std::size_t total_;
  bool enabled_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace topomatch::cli
