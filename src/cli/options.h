#pragma once
// Command-line pieces several subcommands share: the pipeline's and the
// descriptor's flags, progress on a terminal.

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "db/preset.h"
#include "reeb/pipeline.h"

namespace topomatch::cli {

/// --preset NAME on `cmd` (added once, however many flag groups bind to it):
/// after parsing, every pipeline and match flag of `cmd` that was not given
/// takes the named preset's value (db/preset.h); explicit flags win.
struct PresetBinding {
  std::string name{default_preset};
  std::vector<std::function<void(const Configuration&)>> appliers;
};
PresetBinding& preset_binding(CLI::App& cmd);

/// The configuration a command ran with: the preset's name and the options.
Configuration configuration_of(CLI::App& cmd, const PipelineOptions& pipeline, const MatchOptions& match);

/// Adds --rnum, --base-radius, --no-resample, --resample-factor, --no-shortcuts,
/// --denoise, --fill-holes, --area-bins, each defaulting to the default preset's value and
/// bound to --preset (preset_binding). Other fields of `options` are kept.
void add_pipeline_flags(CLI::App& cmd, PipelineOptions& options);

/// Adds --descriptor mrg|d2 (default: the value held in `descriptor`).
void add_descriptor_flag(CLI::App& cmd, std::string& descriptor, const std::string& help);

/// Adds --db FILE, repeatable: `databases` (which holds the default) gets
/// every file given, one per --db; several are shards read as one
/// (db/shards.h). The first is the database, the others more_databases().
void add_databases_flag(CLI::App& cmd, std::vector<std::string>& databases);
std::vector<std::filesystem::path> more_databases(const std::vector<std::string>& databases);

/// Progress is shown on stderr when it is a terminal, or always after
/// force_progress() (the global --progress flag). Never on stdout.
void force_progress();
bool progress_enabled();

/// A PipelineOptions::on_stage callback printing "LABEL: stage..." on one
/// stderr line while a single model is built (when progress_enabled());
/// an empty function otherwise. Call end_stage_progress() after the build.
std::function<void(const std::string&)> stage_progress(const std::string& label);
void end_stage_progress();

/// Prints "done/total, rate, time left" on stderr when progress_enabled().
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
