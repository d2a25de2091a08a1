// topomatch index PATH... [--db FILE] [--rebuild] [pipeline flags] [--descriptor mrg|d2|both]
//                 [--dask ADDRESS|local:N [--retries N] [--timeout S] [--memory-limit SIZE] [--shards DIR]]

#include <fmt/format.h>

#include <cstdio>
#include <memory>

#include "api/api.h"
#include "api/json.h"
#include "cli/commands.h"
#include "cli/help_format.h"
#include "cli/options.h"
#include "cli/python_driver.h"

namespace topomatch::cli {

namespace {

struct IndexArgs {
  std::vector<std::string> inputs;
  std::string db = default_database_name;
  bool rebuild = false;
  std::string descriptor = "both";
  IndexOptions options;
  std::string dask;  // scheduler address or local:N: run the Python driver
  int retries = 2;
  double timeout = 0;
  std::string memory_limit;
  std::string shards;
  int batch_size = 64;
};

// --dask: the same index run by the Python driver, given this command's options.
[[noreturn]] void run_distributed(const IndexArgs& a, CLI::App& cmd) {
  const std::string preset = preset_binding(cmd).name;
  const Configuration c = configuration_of(cmd, a.options.pipeline, preset_configuration(preset).match);
  const nlohmann::json d2 = {{"pairs", a.options.d2.pairs}, {"bins", a.options.d2.bins}, {"seed", a.options.d2.seed}};
  std::vector<std::string> argv{"--dask",       a.dask,
                                "--db",         a.db,
                                "--descriptor", a.descriptor,
                                "--settings",   api::settings_json(c).dump(),
                                "--d2",         d2.dump(),
                                "--retries",    std::to_string(a.retries),
                                "--timeout",    fmt::format("{}", a.timeout)};
  if (a.rebuild) argv.push_back("--rebuild");
  if (!a.memory_limit.empty()) argv.insert(argv.end(), {"--memory-limit", a.memory_limit});
  if (!a.shards.empty()) argv.insert(argv.end(), {"--shards", a.shards, "--batch-size", std::to_string(a.batch_size)});
  if (progress_enabled()) argv.push_back("--progress");
  argv.push_back("--");
  argv.insert(argv.end(), a.inputs.begin(), a.inputs.end());
  exec_python_driver(argv);
}

}  // namespace

void add_index_command(CLI::App& app, Registry& registry) {
  using Args = IndexArgs;
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("index", "Add mesh files and folders to a shape database");
  cmd->add_option("PATH", args->inputs, "Mesh files, or folders searched recursively for mesh files")->required();
  cmd->add_option("--db", args->db, "Database file")->capture_default_str();
  cmd->add_flag("--rebuild", args->rebuild, "Rebuild a database made with other parameters (deletes its models)");
  cmd->add_option("--descriptor", args->descriptor, "Descriptors to build")
      ->check(CLI::IsMember({"mrg", "d2", "both"}))
      ->capture_default_str();
  add_pipeline_flags(*cmd, args->options.pipeline);
  cmd->add_option("--d2-pairs", args->options.d2.pairs, "D2: point pairs sampled")
      ->check(in_range(2u))
      ->capture_default_str();
  cmd->add_option("--d2-bins", args->options.d2.bins, "D2: histogram bins")
      ->check(in_range(1u, 1'000'000u))
      ->capture_default_str();
  cmd->add_option("--d2-seed", args->options.d2.seed, "D2: sampling seed")->capture_default_str();
  cmd->add_option("--dask", args->dask,
                  "Build on a Dask cluster: the scheduler's address (tcp://HOST:PORT) or local:N for N local worker "
                  "processes; runs python3 -m topomatch.distributed (docs/scale.md)");
  cmd->add_option("--retries", args->retries, "--dask: tries of a file after the first before it is recorded as failed")
      ->check(CLI::Range(0, 100))
      ->capture_default_str();
  cmd->add_option("--timeout", args->timeout, "--dask: seconds one build may take (0: no limit)")
      ->check(CLI::Range(0.0, 1e7));
  cmd->add_option("--memory-limit", args->memory_limit, "--dask: memory of one build (e.g. 2G; K, M, G suffixes)");
  cmd->add_option("--shards", args->shards,
                  "--dask: write one shard database per batch into this folder instead of --db (db merge joins them)");
  cmd->add_option("--batch-size", args->batch_size, "--dask --shards: files per shard")
      ->check(CLI::Range(1, 1'000'000))
      ->capture_default_str();
  registry[cmd] = [args, cmd] {
    if (!args->dask.empty()) return run_distributed(*args, *cmd);
    Stopwatch watch;
    IndexOptions options = args->options;
    options.build_mrg = args->descriptor != "d2";
    options.build_d2 = args->descriptor != "mrg";
    const std::vector<std::filesystem::path> inputs(args->inputs.begin(), args->inputs.end());
    Progress progress("index", 0);
    const IndexSummary s =
        api::index_database(args->db, inputs, options, args->rebuild,
                            [&](std::size_t done, std::size_t total) { progress.update(done, total); });
    progress.finish();
    for (const IndexFailure& f : s.failures) std::fprintf(stderr, "topomatch: failed: %s\n", f.error.c_str());
    const std::string repaired =
        s.repaired ? fmt::format(" ({} with damaged stored descriptors, rebuilt)", s.repaired) : "";
    std::printf("%s", fmt::format("{}: indexed {}{}, skipped {}, failed {} of {} files in {:.1f} s\n", args->db,
                                  s.indexed, repaired, s.skipped, s.failed, s.total, watch.lap() / 1000)
                          .c_str());
    std::fflush(stdout);
    if (s.failed > 0) throw ExitRequest{exit_failure};
  };
}

}  // namespace topomatch::cli
