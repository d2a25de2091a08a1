// topomatch matrix [--db FILE] -o sim.tsv [--descriptor mrg|d2]

#include <fmt/format.h>

#include <cstdio>
#include <map>
#include <memory>

#include "cli/commands.h"
#include "cli/match_flags.h"
#include "cli/options.h"
#include "common/error.h"
#include "common/timer.h"
#include "db/database.h"
#include "db/matrix.h"
#include "db/search.h"

namespace topomatch::cli {

/// Entries of `db` with unique names (matrix rows and .cla ids are names).
std::vector<Entry> entries_with_unique_names(const Database& db, Descriptor descriptor) {
  std::vector<Entry> entries = db.load_entries(descriptor);
  std::map<std::string, const Entry*> seen;
  for (const Entry& e : entries) {
    auto [it, inserted] = seen.emplace(e.name, &e);
    if (!inserted)
      throw InputError(fmt::format("{}: model name '{}' is used by two files ({} and {}); matrix rows need unique names",
                                   db.path().string(), e.name, it->second->path, e.path));
  }
  if (entries.empty()) throw InputError(fmt::format("{}: no model with a {} descriptor", db.path().string(),
                                                    descriptor_name(descriptor)));
  return entries;
}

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
  cmd->add_option("--descriptor", args->descriptor, "Descriptor to compare")
      ->check(CLI::IsMember({"mrg", "d2"}))
      ->capture_default_str();
  add_match_flags(*cmd, args->match);
  registry[cmd] = [args] {
    Stopwatch watch;
    Descriptor descriptor = parse_descriptor(args->descriptor);
    Database db = Database::open(args->db);
    std::vector<Entry> entries = entries_with_unique_names(db, descriptor);
    Progress progress("matrix rows", entries.size());
    SimilarityMatrix m = similarity_matrix(entries, descriptor, args->match, [&](std::size_t done, std::size_t) {
      progress.update(done);
    });
    progress.finish();
    write_matrix_tsv(m, std::filesystem::path(args->output));
    std::size_t pairs = entries.size() * (entries.size() + 1) / 2;
    std::fprintf(args->output == "-" ? stderr : stdout, "%s",
                 fmt::format("{}: {} x {} {} similarities ({} pairs) in {:.1f} s\n", args->output, m.size(), m.size(),
                             args->descriptor, pairs, watch.lap() / 1000)
                     .c_str());
    std::fflush(stdout);
  };
}

}  // namespace topomatch::cli
