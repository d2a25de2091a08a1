// topomatch eval --classes F.cla (--db FILE | --matrix sim.tsv) [--descriptor mrg|d2] [--json] [--pr-out FILE]

#include <fmt/format.h>

#include <cstdio>
#include <memory>

#include "api/api.h"
#include "api/json.h"
#include "cli/commands.h"
#include "cli/match_flags.h"
#include "cli/options.h"

namespace topomatch::cli {
namespace {

std::string stats_row(const std::string& label, const RetrievalStats& s) {
  return fmt::format("{:<16} {:>7} {:>6.3f} {:>6.3f} {:>6.3f} {:>6.3f} {:>6.3f} {:>6.3f}\n", label, s.queries, s.nn,
                     s.ft, s.st, s.e, s.dcg, s.map);
}

void print_eval(const EvalResult& r, std::FILE* to = stdout) {
  std::string text = fmt::format("{:<16} {:>7} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6}\n", "class", "queries", "NN", "FT",
                                 "ST", "E", "DCG", "mAP");
  for (std::size_t c = 0; c < r.class_names.size(); ++c) text += stats_row(r.class_names[c], r.per_class[c]);
  text += stats_row("all", r.overall);
  text += "PR curve (recall: precision):";
  for (std::size_t i = 0; i < r.pr_recall.size(); ++i)
    text += fmt::format(" {:.2f}:{:.3f}", r.pr_recall[i], r.pr_precision[i]);
  text += "\n";
  std::fprintf(to, "%s", text.c_str());
}

}  // namespace

void add_eval_command(CLI::App& app, Registry& registry) {
  struct Args {
    std::string classes;
    std::vector<std::string> dbs;
    std::string matrix;
    std::string descriptor = "mrg";
    std::string pr_out;
    std::string matrix_format, ids;
    bool json = false;
    MatchOptions match;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("eval", "Princeton Shape Benchmark retrieval statistics");
  cmd->add_option("--classes", args->classes, "Classification in PSB .cla format")->required();
  auto* db_opt = cmd->add_option("--db", args->dbs, "Database to compare all pairs of; repeat for shards read as one")
                     ->allow_extra_args(false);
  auto* matrix_opt = cmd->add_option("--matrix", args->matrix,
                                     "Matrix file from `topomatch matrix` or a benchmark: TSV, PSB .matrix or SHREC");
  cmd->add_option("--matrix-format", args->matrix_format,
                  "Format of --matrix: tsv, psb or shrec (default: psb for a .matrix name, else tsv when the file "
                  "starts with a tab, else shrec)")
      ->check(CLI::IsMember({"tsv", "psb", "shrec"}));
  cmd->add_option("--ids", args->ids, "Name-to-benchmark-id file (NAME ID per line; docs/formats.md)");
  db_opt->excludes(matrix_opt);
  add_descriptor_flag(*cmd, args->descriptor, "Descriptor to compare (with --db)");
  cmd->add_flag("--json", args->json, "Print one JSON object");
  cmd->add_option("--pr-out", args->pr_out, "Write the precision-recall curve as TSV (- for standard output)");
  add_match_flags(*cmd, args->match);
  registry[cmd] = [args, cmd] {
    if (args->json && args->pr_out == "-")
      throw CLI::ValidationError("--pr-out", "- would mix the curve with --json on standard output; give a file");
    if (args->dbs.empty() == args->matrix.empty())
      throw CLI::RequiredError("eval: give one of --db or --matrix", CLI::ExitCodes::RequiredError);
    api::EvaluationOptions options;
    options.classes = args->classes;
    if (!args->dbs.empty()) {
      options.database = args->dbs.front();
      options.more_databases = more_databases(args->dbs);
    }
    options.matrix = args->matrix;
    if (!args->matrix_format.empty()) options.matrix_format = parse_matrix_format(args->matrix_format);
    options.ids = args->ids;
    options.match = args->match;
    if (!args->dbs.empty()) options.descriptor = parse_descriptor(args->descriptor);
    Progress progress("matrix rows", 0);
    const api::Evaluation evaluation =
        api::evaluate_retrieval(options, [&](std::size_t done, std::size_t total) { progress.update(done, total); });
    if (!args->dbs.empty()) progress.finish();
    if (!args->pr_out.empty()) api::write_pr_tsv(evaluation.result, args->pr_out);
    if (args->pr_out == "-" && !args->json) {  // standard output holds the curve; the table goes beside it
      std::fflush(stdout);
      print_eval(evaluation.result, stderr);
      return;
    }
    if (args->json) {
      nlohmann::json out = api::eval_json(options, evaluation);
      out["made_with"] = api::provenance_json(configuration_of(*cmd, PipelineOptions{}, args->match));
      out["made_with"].erase("mrg");  // a database's or matrix's own, not this command's
      std::printf("%s\n", out.dump(2).c_str());
    } else print_eval(evaluation.result);
    std::fflush(stdout);
  };
}

}  // namespace topomatch::cli
