// topomatch search QUERY [--db FILE] [-k 10] [--json] [--descriptor mrg|d2] [--exhaustive]

#include <fmt/format.h>

#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "cli/match_flags.h"
#include "cli/options.h"
#include "common/timer.h"
#include "db/database.h"
#include "db/query.h"
#include "db/search.h"

namespace topomatch::cli {

void add_search_command(CLI::App& app, Registry& registry) {
  struct Args {
    std::string query;
    std::string db = default_database_name;
    std::size_t k = 10;
    bool json = false;
    bool exhaustive = false;
    std::string descriptor = "mrg";
    MatchOptions match;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("search", "Find the models most similar to a query");
  cmd->add_option("QUERY", args->query, "Mesh file, MRG file, or the name of a model in the database")->required();
  cmd->add_option("--db", args->db, "Database file")->capture_default_str();
  cmd->add_option("-k", args->k, "Number of results")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_flag("--json", args->json, "Print one JSON object");
  cmd->add_option("--descriptor", args->descriptor, "Descriptor to compare")
      ->check(CLI::IsMember({"mrg", "d2"}))
      ->capture_default_str();
  cmd->add_flag("--exhaustive", args->exhaustive, "Compare with every model (no upper-bound pruning)");
  add_match_flags(*cmd, args->match);
  registry[cmd] = [args] {
    Stopwatch watch;
    Descriptor descriptor = parse_descriptor(args->descriptor);
    Database db = Database::open(args->db);
    std::size_t missing = 0;
    std::vector<Entry> entries = db.load_entries(descriptor, &missing);
    double load_ms = watch.lap();
    std::string label;
    Query query = resolve_query(args->query, entries, descriptor, db.params(), &label);
    double query_ms = watch.lap();
    SearchOptions options;
    options.k = args->k;
    options.prune = !args->exhaustive;
    options.match = args->match;
    SearchResult r = search(query, entries, descriptor, options);
    double search_ms = watch.lap();
    if (args->json) {
      nlohmann::json results = nlohmann::json::array();
      for (std::size_t i = 0; i < r.hits.size(); ++i) {
        const Entry& e = entries[r.hits[i].entry];
        results.push_back({{"rank", i + 1}, {"name", e.name}, {"similarity", r.hits[i].similarity}, {"path", e.path}});
      }
      nlohmann::json out = {{"query", args->query},
                            {"database", args->db},
                            {"descriptor", args->descriptor},
                            {"k", args->k},
                            {"models", entries.size()},
                            {"models_without_descriptor", missing},
                            {"comparisons", r.comparisons},
                            {"saved", r.saved},
                            {"time_ms", {{"load", load_ms}, {"query", query_ms}, {"search", search_ms}}},
                            {"results", std::move(results)}};
      std::printf("%s\n", out.dump(2).c_str());
    } else {
      std::printf("%s", fmt::format("query: {}\n{:>4}  {:>10}  {:<20}  {}\n", label, "rank", "similarity", "name",
                                    "path")
                            .c_str());
      for (std::size_t i = 0; i < r.hits.size(); ++i) {
        const Entry& e = entries[r.hits[i].entry];
        std::printf("%s", fmt::format("{:>4}  {:>10.6f}  {:<20}  {}\n", i + 1, r.hits[i].similarity, e.name, e.path)
                              .c_str());
      }
      std::printf("%s", fmt::format("# {} models, {} comparisons, {} saved by the bound, {:.1f} ms\n", entries.size(),
                                    r.comparisons, r.saved, search_ms)
                            .c_str());
    }
    std::fflush(stdout);
  };
}

}  // namespace topomatch::cli
