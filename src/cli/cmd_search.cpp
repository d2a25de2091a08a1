// topomatch search QUERY [--db FILE]... [-k 10] [--json] [--descriptor mrg|d2] [--exhaustive]

#include <fmt/format.h>

#include <cstdio>
#include <memory>

#include "api/api.h"
#include "api/json.h"
#include "cli/commands.h"
#include "cli/help_format.h"
#include "cli/match_flags.h"
#include "cli/options.h"

namespace topomatch::cli {
namespace {

void print_search(const api::DatabaseSearch& s) {
  const bool shards = s.databases.size() > 1;  // then each hit says which file holds it
  std::printf("%s", fmt::format("query: {}\n{:>4}  {:>10}  {:<20}  {}{}\n", s.query_label, "rank", "similarity", "name",
                                "path", shards ? "  (database)" : "")
                        .c_str());
  for (std::size_t i = 0; i < s.result.hits.size(); ++i) {
    const Entry& e = s.entry(s.result.hits[i]);
    const std::string where = shards ? fmt::format("  ({})", s.database_of(s.result.hits[i])) : "";
    std::printf(
        "%s", fmt::format("{:>4}  {:>10.6f}  {:<20}  {}{}\n", i + 1, s.result.hits[i].similarity, e.name, e.path, where)
                  .c_str());
  }
  std::printf("%s", fmt::format("# {} models, {} comparisons, {} saved by the bound, {:.1f} ms\n", s.entries.size(),
                                s.result.comparisons, s.result.saved, s.search_ms)
                        .c_str());
}

}  // namespace

void add_search_command(CLI::App& app, Registry& registry) {
  struct Args {
    std::string query;
    std::vector<std::string> dbs{default_database_name};
    std::size_t k = 10;
    bool json = false;
    bool exhaustive = false;
    std::size_t max_comparisons = 0;
    std::string descriptor = "mrg";
    MatchOptions match;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("search", "Find the models most similar to a query");
  cmd->add_option("QUERY", args->query, "Mesh file, MRG file, or the name of a model in the database")->required();
  add_databases_flag(*cmd, args->dbs);
  cmd->add_option("-k", args->k, "Number of results")->check(in_range<std::size_t>(1))->capture_default_str();
  cmd->add_flag("--json", args->json, "Print one JSON object");
  add_descriptor_flag(*cmd, args->descriptor, "Descriptor to compare");
  cmd->add_flag("--exhaustive", args->exhaustive, "Compare with every model (no upper-bound pruning)");
  cmd->add_option("--max-comparisons", args->max_comparisons,
                  "Approximate search: compare at most N models, highest bounds first (0: exact)")
      ->capture_default_str();
  add_match_flags(*cmd, args->match);
  registry[cmd] = [args, cmd] {
    api::DatabaseSearchOptions options;
    options.database = args->dbs.front();
    options.more_databases = more_databases(args->dbs);
    options.descriptor = parse_descriptor(args->descriptor);
    options.search.k = args->k;
    options.search.prune = !args->exhaustive;
    options.search.max_comparisons = args->max_comparisons;
    options.search.match = args->match;
    const api::DatabaseSearch s = api::search_database(args->query, options);
    if (args->json) {
      nlohmann::json out = api::search_json(args->query, options, s);
      PipelineOptions built_with = pipeline_options_for(s.mrg_params);  // the database's, not the flags'
      out["made_with"] = api::provenance_json(configuration_of(*cmd, built_with, args->match));
      std::printf("%s\n", out.dump(2).c_str());
    } else print_search(s);
    std::fflush(stdout);
  };
}

}  // namespace topomatch::cli
