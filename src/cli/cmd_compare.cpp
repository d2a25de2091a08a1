// topomatch compare A B [...]: SIM of two models (meshes or MRG files), their
// corresponding R-nodes, or the similarity matrix of more than two.

#include <fmt/format.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <iostream>
#include <optional>

#include "cli/commands.h"
#include "cli/match_flags.h"
#include "cli/options.h"
#include "common/error.h"
#include "db/matrix.h"
#include "match/match.h"

namespace topomatch::cli {
namespace {

nlohmann::json ids_json(const std::vector<NodeId>& ids) {
  nlohmann::json list = nlohmann::json::array();
  for (NodeId id : ids) list.push_back(id.value);
  return list;
}

std::string ids_text(const std::vector<NodeId>& ids) {
  std::string text;
  for (NodeId id : ids) text += (text.empty() ? "" : ",") + std::to_string(id.value);
  return text;
}

}  // namespace

void add_compare_command(CLI::App& app, Registry& registry) {
  struct Args {
    std::vector<std::string> inputs;
    std::string out;
    bool json = false, pairs = false;
    MatchOptions match;
    PipelineOptions pipeline;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "compare", "Similarity of two models; with more than two, their similarity matrix as TSV");
  cmd->add_option("INPUTS", args->inputs, "Mesh or MRG files (two or more)")->required()->expected(2, 1 << 20);
  cmd->add_flag("--json", args->json, "Print one JSON object (two inputs)");
  cmd->add_flag("--pairs", args->pairs, "List the matched R-node pairs (two inputs)");
  cmd->add_option("-o,--output", args->out, "Write the matrix TSV here (- or nothing: standard output)");
  add_match_flags(*cmd, args->match);
  add_pipeline_flags(*cmd, args->pipeline);
  registry[cmd] = [args] {
    const auto& inputs = args->inputs;
    std::vector<std::optional<Mrg>> mrgs(inputs.size());
    std::vector<std::string> errors(inputs.size());
    Progress progress("building MRGs", inputs.size());
    std::atomic<std::size_t> done = 0;
    tbb::parallel_for(std::size_t{0}, inputs.size(), [&](std::size_t i) {
      try {
        mrgs[i] = mrg_of(inputs[i], args->pipeline);
      } catch (const Error& e) {
        errors[i] = e.what();
      }
      progress.update(++done);
    });
    progress.finish();
    for (const std::string& e : errors)
      if (!e.empty()) throw InputError(e);

    if (inputs.size() == 2) {
      MatchResult result = match(*mrgs[0], *mrgs[1], args->match);
      if (args->json) {
        nlohmann::json out = {{"a", inputs[0]}, {"b", inputs[1]}, {"similarity", result.similarity},
                              {"matches", result.stats.matches}, {"boundary_set_matches", result.stats.set_matches}};
        if (args->pairs) {
          nlohmann::json list = nlohmann::json::array();
          for (const MatchedPair& p : result.pairs)
            list.push_back({{"level", p.level}, {"a", ids_json(p.r_nodes)}, {"b", ids_json(p.s_nodes)}, {"sim", p.sim}});
          out["pairs"] = std::move(list);
        }
        fmt::print("{}\n", out.dump(2));
      } else {
        fmt::print("{:.6f}\n", result.similarity);
        if (args->pairs) {
          fmt::print("{:>5} {:>16} {:>16} {:>10}\n", "level", model_name(inputs[0]), model_name(inputs[1]), "sim");
          for (const MatchedPair& p : result.pairs)
            fmt::print("{:>5} {:>16} {:>16} {:>10.6f}\n", p.level, ids_text(p.r_nodes), ids_text(p.s_nodes), p.sim);
        }
      }
      return;
    }

    std::vector<PreparedMrg> prepared;
    prepared.reserve(inputs.size());
    for (std::size_t i = 0; i < inputs.size(); ++i) prepared.emplace_back(*mrgs[i], inputs[i]);
    SimilarityMatrix matrix;
    for (const std::string& input : inputs) matrix.names.push_back(model_name(input));
    const std::size_t n = inputs.size();
    matrix.values.assign(n * n, 0.0);
    tbb::enumerable_thread_specific<MatchScratch> scratch;
    tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
      MatchScratch& local = scratch.local();
      for (std::size_t j = i; j < n; ++j)
        matrix.at(i, j) = matrix.at(j, i) = similarity(prepared[i], prepared[j], args->match, local);
    });
    if (args->out.empty())
      write_matrix_tsv(matrix, std::cout);
    else
      write_matrix_tsv(matrix, std::filesystem::path(args->out));
  };
}

}  // namespace topomatch::cli
