// topomatch matrix [--db FILE] -o sim.tsv [--descriptor mrg|d2]

#include <fmt/format.h>

#include <cstdio>
#include <memory>

#include "api/api.h"
#include "cli/commands.h"
#include "cli/match_flags.h"
#include "cli/options.h"

namespace topomatch::cli {

void add_matrix_command(CLI::App& app, Registry& registry) {
  struct Args {
    std::vector<std::string> dbs{default_database_name};
    std::string output;
    std::string descriptor = "mrg";
    std::string format;
    std::string classes, ids;
    MatchOptions match;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "matrix", "Similarity of every pair of models: a TSV matrix, or a PSB or SHREC dissimilarity matrix");
  add_databases_flag(*cmd, args->dbs);
  cmd->add_option("-o,--output", args->output, "File to write (- for standard output)")->required();
  cmd->add_option("--format", args->format,
                  "tsv (similarities with names), psb (binary .matrix) or shrec (ASCII) dissimilarities 1 - SIM; "
                  "default: psb for a .matrix name, else tsv")
      ->check(CLI::IsMember({"tsv", "psb", "shrec"}));
  cmd->add_option("--classes", args->classes,
                  "PSB .cla classification: rows in its order, named by its ids (required for psb and shrec)");
  cmd->add_option("--ids", args->ids, "Name-to-benchmark-id file (NAME ID per line; docs/formats.md)");
  add_descriptor_flag(*cmd, args->descriptor, "Descriptor to compare");
  add_match_flags(*cmd, args->match);
  registry[cmd] = [args] {
    Stopwatch watch;
    Progress progress("matrix rows", 0);
    const SimilarityMatrix m = api::database_matrix(
        args->dbs.front(), parse_descriptor(args->descriptor), args->match,
        [&](std::size_t done, std::size_t total) { progress.update(done, total); }, more_databases(args->dbs));
    progress.finish();
    api::MatrixFileOptions options;
    if (!args->format.empty()) options.format = parse_matrix_format(args->format);
    options.classes = args->classes;
    options.ids = args->ids;
    const api::MatrixFile file = api::write_matrix_file(m, args->output, options);
    const std::size_t pairs = m.size() * (m.size() + 1) / 2;
    std::string kind = "similarities";
    if (file.format != MatrixFormat::tsv)
      kind = fmt::format("dissimilarities 1 - SIM in {} form", matrix_format_name(file.format));
    std::string left_out;
    if (file.left_out > 0) left_out = fmt::format(", {} models not in the classification left out", file.left_out);
    std::fprintf(args->output == "-" ? stderr : stdout, "%s",
                 fmt::format("{}: {} x {} {} {} ({} pairs) in {:.1f} s{}\n", args->output, file.models, file.models,
                             args->descriptor, kind, pairs, watch.lap() / 1000, left_out)
                     .c_str());
    std::fflush(stdout);
  };
}

}  // namespace topomatch::cli
