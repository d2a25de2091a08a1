// topomatch db list|remove|rename|merge [--db FILE]: the models of a database; merging shards.

#include <fmt/format.h>

#include <cstdio>
#include <memory>

#include "api/api.h"
#include "api/json.h"
#include "cli/commands.h"
#include "cli/options.h"

namespace topomatch::cli {
namespace {

void print(const std::string& text) {
  std::fputs(text.c_str(), stdout);
  std::fflush(stdout);
}

std::string short_hash(const std::string& hash) { return hash.substr(0, 12); }

void print_merge(const std::string& db, const MergeSummary& s, bool json) {
  for (const MergeConflict& c : s.conflicts) {
    std::string others;
    for (const RowVersion& v : c.others) others += fmt::format(", {} in {}", short_hash(v.hash), v.database);
    std::fprintf(stderr, "%s",
                 fmt::format("topomatch: conflict: {}: kept {} of {} (the newest); other content{}\n", c.path,
                             short_hash(c.kept.hash), c.kept.database, others)
                     .c_str());
  }
  for (const DamagedRow& d : s.damaged)
    std::fprintf(stderr, "%s",
                 fmt::format("topomatch: damaged: {}: {}: a stored descriptor fails its checks; not copied (run "
                             "`topomatch index` on the file to rebuild it)\n",
                             d.database, d.path)
                     .c_str());
  if (json) return print(api::merge_json(s).dump(2) + "\n");
  print(
      fmt::format("{}: merged {} shard(s), {} rows: {} written, {} unchanged, {} older left out, {} conflict(s), {} "
                  "damaged left out\n",
                  db, s.shards, s.rows, s.written, s.unchanged, s.older, s.conflicts.size(), s.damaged.size()));
}

}  // namespace

void add_db_command(CLI::App& app, Registry& registry) {
  struct Args {
    std::string db = default_database_name;
    bool json = false;
    std::vector<std::string> items, shards;
    std::string item, name;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("db", "List, remove and rename the models of a database; merge shards");
  cmd->require_subcommand(1);
  cmd->add_option("--db", args->db, "Database file")->capture_default_str();
  CLI::App* list = cmd->add_subcommand("list", "Every model: name, status, vertices, R-nodes, path");
  list->add_flag("--json", args->json, "Print one JSON array");
  CLI::App* remove = cmd->add_subcommand("remove", "Remove models (by name or path); other models are kept");
  remove->add_option("MODELS", args->items, "Model names or paths")->required();
  CLI::App* rename = cmd->add_subcommand("rename", "Give a model another name (matrix rows and .cla ids use it)");
  rename->add_option("MODEL", args->item, "Model name or path")->required();
  rename->add_option("NAME", args->name, "New name")->required();
  CLI::App* merge =
      cmd->add_subcommand("merge", "Merge database shards into --db: the newest row per path (docs/database.md)");
  merge->add_option("SHARD", args->shards, "Shard databases, same schema and parameters")->required();
  merge->add_flag("--json", args->json, "Print one JSON object");
  registry[cmd] = [args, list, remove, rename, merge] {
    if (merge->parsed()) {
      const std::vector<std::filesystem::path> shards(args->shards.begin(), args->shards.end());
      Progress progress("merge", 0);
      const MergeSummary s = api::merge_shards(
          args->db, shards, [&](std::size_t done, std::size_t total) { progress.update(done, total); });
      progress.finish();
      print_merge(args->db, s, args->json);
      if (!s.damaged.empty()) throw ExitRequest{exit_failure};
      return;
    }
    if (list->parsed()) {
      const std::vector<ModelRecord> rows = api::database_models(args->db);
      if (args->json) return print(api::models_json(rows).dump(2) + "\n");
      std::string text = fmt::format("{:<20} {:<6} {:>9} {:>7}  {}\n", "name", "status", "vertices", "R-nodes", "path");
      for (const ModelRecord& r : rows)
        text += fmt::format("{:<20} {:<6} {:>9} {:>7}  {}\n", r.name, r.ok ? "ok" : "failed", r.stats.vertices,
                            r.rnodes, r.path);
      return print(text + fmt::format("# {} models in {}\n", rows.size(), args->db));
    }
    if (remove->parsed()) {
      const std::vector<std::string> removed = api::remove_models(args->db, args->items);
      return print(fmt::format("{}: removed {} model(s)\n", args->db, removed.size()));
    }
    if (rename->parsed()) {
      const std::string path = api::rename_model(args->db, args->item, args->name);
      print(fmt::format("{}: {} is now named '{}'\n", args->db, path, args->name));
    }
  };
}

}  // namespace topomatch::cli
