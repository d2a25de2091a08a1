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
    std::string db = default_database_name;
    std::string output;
    std::string descriptor = "mrg";
    MatchOptions match;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("matrix", "Similarity of every pair of models, as a TSV matrix");
  cmd->add_option("--db", args->db, "Database file")->capture_default_str();
  cmd->add_option("-o,--output", args->output, "TSV file to write (- for standard output)")->required();
  add_descriptor_flag(*cmd, args->descriptor, "Descriptor to compare");
  add_match_flags(*cmd, args->match);
  registry[cmd] = [args] {
    Stopwatch watch;
    Progress progress("matrix rows", 0);
    const SimilarityMatrix m =
        api::database_matrix(args->db, parse_descriptor(args->descriptor), args->match,
                             [&](std::size_t done, std::size_t total) { progress.update(done, total); });
    progress.finish();
    write_matrix_tsv(m, std::filesystem::path(args->output));
    const std::size_t pairs = m.size() * (m.size() + 1) / 2;
    std::fprintf(args->output == "-" ? stderr : stdout, "%s",
                 fmt::format("{}: {} x {} {} similarities ({} pairs) in {:.1f} s\n", args->output, m.size(), m.size(),
                             args->descriptor, pairs, watch.lap() / 1000)
                     .c_str());
    std::fflush(stdout);
  };
}

}  // namespace topomatch::cli
