#pragma once
// Command-line pieces several subcommands share: the pipeline's flags, JSON
// output, progress on a terminal.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstddef>
#include <string>

#include "common/timer.h"
#include "db/index.h"  // model_name
#include "reeb/mrg.h"
#include "reeb/pipeline.h"

namespace topomatch::cli {

/// Adds --rnum, --base-radius, --no-resample, --resample-factor, --no-shortcuts,
/// --denoise, each defaulting to the paper's values held in `options`.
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
