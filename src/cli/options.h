#pragma once
// Command-line pieces several subcommands share: the pipeline's flags, JSON
// output, progress on a terminal.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "common/timer.h"
#include "db/index.h"  // model_name
#include "db/preset.h"
#include "reeb/mrg.h"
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
/// --denoise, --area-bins, each defaulting to the default preset's value and
/// bound to --preset (preset_binding). Other fields of `options` are kept.
void add_pipeline_flags(CLI::App& cmd, PipelineOptions& options);

/// True if `path` names an MRG file (by extension .tmrg or .json, or by content).
bool is_mrg_path(const std::string& path);

/// The MRG of `path`: read if it is an MRG file, otherwise built with `options`.
Mrg mrg_of(const std::string& path, const PipelineOptions& options);

nlohmann::json to_json(const StageTimes& times);
nlohmann::json to_json(const MeshStats& stats);
nlohmann::json to_json(const MrgParams& params);  ///< reeb/mrg_io.h's mrg_params_to_json

/// Prints "done/total, rate, time left" on stderr, only when stderr is a terminal.
class Progress {
public:
  Progress(std::string label, std::size_t total);
  void update(std::size_t done);
  void finish();

private:
  std::string label_;
  std::size_t total_;
  bool enabled_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace topomatch::cli
