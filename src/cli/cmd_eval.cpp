// topomatch eval --classes F.cla (--db FILE | --matrix sim.tsv) [--descriptor mrg|d2] [--json] [--pr-out FILE]

#include <fmt/format.h>

#include <cstdio>
#include <fstream>
#include <memory>

#include "cli/commands.h"
#include "cli/match_flags.h"
#include "cli/options.h"
#include "common/error.h"
#include "common/safe_write.h"
#include "db/database.h"
#include "db/eval.h"
#include "db/matrix.h"
#include "db/search.h"

namespace topomatch::cli {

std::vector<Entry> entries_with_unique_names(const Database& db, Descriptor descriptor);  // cmd_matrix.cpp

namespace {

nlohmann::json stats_json(const RetrievalStats& s) {
  return {{"queries", s.queries}, {"nn", s.nn}, {"ft", s.ft}, {"st", s.st}, {"e", s.e}, {"dcg", s.dcg}, {"map", s.map}};
}

std::string stats_row(const std::string& label, const RetrievalStats& s) {
  return fmt::format("{:<16} {:>7} {:>6.3f} {:>6.3f} {:>6.3f} {:>6.3f} {:>6.3f} {:>6.3f}\n", label, s.queries, s.nn,
                     s.ft, s.st, s.e, s.dcg, s.map);
}

}  // namespace

void add_eval_command(CLI::App& app, Registry& registry) {
  struct Args {
    std::string classes;
    std::string db;
    std::string matrix;
    std::string descriptor = "mrg";
    std::string pr_out;
    bool json = false;
    MatchOptions match;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("eval", "Princeton Shape Benchmark retrieval statistics");
  cmd->add_option("--classes", args->classes, "Classification in PSB .cla format")->required();
  auto* db_opt = cmd->add_option("--db", args->db, "Database to compare all pairs of");
  auto* matrix_opt = cmd->add_option("--matrix", args->matrix, "Similarity matrix TSV from `topomatch matrix`");
  db_opt->excludes(matrix_opt);
  cmd->add_option("--descriptor", args->descriptor, "Descriptor to compare (with --db)")
      ->check(CLI::IsMember({"mrg", "d2"}))
      ->capture_default_str();
  cmd->add_flag("--json", args->json, "Print one JSON object");
  cmd->add_option("--pr-out", args->pr_out, "Write the precision-recall curve as TSV (- for standard output)");
  add_match_flags(*cmd, args->match);
  registry[cmd] = [args] {
    if (args->db.empty() == args->matrix.empty()) throw CLI::RequiredError("eval needs one of --db or --matrix");
    Classification cla = read_cla(args->classes);
    SimilarityMatrix m;
    if (!args->matrix.empty()) {
      m = read_matrix_tsv(args->matrix);
    } else {
      Descriptor descriptor = parse_descriptor(args->descriptor);
      Database db = Database::open(args->db);
      std::vector<Entry> entries = entries_with_unique_names(db, descriptor);
      Progress progress("matrix rows", entries.size());
      m = similarity_matrix(entries, descriptor, args->match, [&](std::size_t done, std::size_t) { progress.update(done); });
      progress.finish();
    }
    EvalResult r = evaluate(m, cla);
    if (!args->pr_out.empty()) {
      std::string out = "recall\tprecision\n";
      for (std::size_t i = 0; i < r.pr_recall.size(); ++i) out += fmt::format("{}\t{}\n", r.pr_recall[i], r.pr_precision[i]);
      write_file_safely(args->pr_out, out, /*allow_stdout=*/true);
    }
    if (args->json) {
      nlohmann::json out = stats_json(r.overall);
      out["source"] = args->matrix.empty() ? args->db : args->matrix;
      if (args->matrix.empty()) out["descriptor"] = args->descriptor;
      out["classes"] = args->classes;
      out["models"] = m.size();
      out["ignored_models"] = r.ignored_models;
      out["singleton_queries"] = r.singleton_queries;
      nlohmann::json per_class = nlohmann::json::array();
      for (std::size_t c = 0; c < r.class_names.size(); ++c) {
        nlohmann::json j = stats_json(r.per_class[c]);
        j["class"] = r.class_names[c];
        per_class.push_back(std::move(j));
      }
      out["per_class"] = std::move(per_class);
      out["pr"] = {{"recall", r.pr_recall}, {"precision", r.pr_precision}};
      std::printf("%s\n", out.dump(2).c_str());
    } else {
      std::string text = fmt::format("{:<16} {:>7} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6}\n", "class", "queries", "NN",
                                     "FT", "ST", "E", "DCG", "mAP");
      for (std::size_t c = 0; c < r.class_names.size(); ++c) text += stats_row(r.class_names[c], r.per_class[c]);
      text += stats_row("all", r.overall);
      text += "PR curve (recall: precision):";
      for (std::size_t i = 0; i < r.pr_recall.size(); ++i)
        text += fmt::format(" {:.2f}:{:.3f}", r.pr_recall[i], r.pr_precision[i]);
      text += "\n";
      std::printf("%s", text.c_str());
    }
    std::fflush(stdout);
  };
}

}  // namespace topomatch::cli
