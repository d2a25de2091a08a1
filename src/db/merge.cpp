#include "db/merge.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <optional>
#include <system_error>

#include "common/error.h"
#include "db/database.h"

namespace topomatch {
namespace {

namespace fs = std::filesystem;

// One input's row of a path: input 0 is the target, 1..n the shards.
struct Candidate {
  std::size_t input = 0;
  std::int64_t indexed_at = 0;
  std::string hash;
};

bool identical(const ModelRecord& a, const ModelRecord& b) {
  return a.path == b.path && a.name == b.name && a.hash == b.hash && a.size == b.size && a.ok == b.ok &&
         a.error == b.error && a.stats == b.stats && a.rnodes == b.rnodes && a.mrg == b.mrg && a.d2 == b.d2 &&
         a.build_ms == b.build_ms && a.indexed_at == b.indexed_at && a.search_sums == b.search_sums &&
         a.search_mrg == b.search_mrg;
}

void require_schema(const Database& db) {
  if (db.schema_version() != database_schema_version)
    throw DatabaseError(fmt::format(
        "{}: schema version {}, a merge needs version {} in every input (`topomatch index` with its files upgrades "
        "it); nothing was written",
        db.path().string(), db.schema_version(), database_schema_version));
}

void require_params(const Database& db, const DatabaseParams& params, const fs::path& reference) {
  if (db.params() != params)
    throw DatabaseError(fmt::format(
        "{}: built with other parameters than {} ({}); a merge needs the same parameters in every shard and the "
        "target; nothing was written",
        db.path().string(), reference.string(), first_params_difference(db.params(), params)));
}

// The shards, opened and checked against each other and the target.
std::vector<Database> open_shards(const fs::path& target, std::span<const fs::path> shards) {
  if (shards.empty()) throw InputError("db merge: no shard given");
  std::vector<Database> dbs;
  std::error_code ec;
  for (const fs::path& shard : shards) {
    if (fs::equivalent(shard, target, ec))
      throw InputError(fmt::format("{}: is the target database itself; nothing was written", shard.string()));
    dbs.push_back(Database::open(shard));
    require_schema(dbs.back());
    require_params(dbs.back(), dbs.front().params(), shards.front());
  }
  return dbs;
}

// The target if it holds anything (a missing or 0-byte file is created).
std::optional<Database> open_target(const fs::path& target, const Database& first_shard) {
  std::error_code ec;
  if (!fs::exists(target, ec) || (fs::is_regular_file(target, ec) && fs::file_size(target, ec) == 0))
    return std::nullopt;
  Database db = Database::open(target);
  require_schema(db);
  require_params(db, first_shard.params(), first_shard.path());
  return db;
}

using Versions = std::map<std::string, std::vector<Candidate>>;

void add_versions(Versions& versions, const std::map<std::string, StoredFile>& files, std::size_t input,
                  const Database& db, MergeSummary* summary) {
  for (const auto& [path, f] : files) {
    if (f.damaged) {
      summary->damaged.push_back({db.path().string(), path});
      continue;
    }
    versions[path].push_back({input, f.indexed_at, f.hash});
  }
}

// What the merge writes: per shard the paths whose kept row it holds, and
// the paths whose target row has the kept row's time (maybe identical).
struct Plan {
  std::vector<std::vector<std::string>> paths;  // [input]
  std::map<std::string, bool> tie_with_target;
  std::size_t total = 0;
};

RowVersion version_of(const Candidate& c, const std::vector<std::string>& names) {
  return {names[c.input], c.hash, c.indexed_at};
}

Plan plan_merge(const Versions& versions, const std::vector<std::string>& names, MergeSummary& summary) {
  Plan plan;
  plan.paths.resize(names.size());
  for (const auto& [path, candidates] : versions) {
    const Candidate* kept = &candidates.front();
    for (const Candidate& c : candidates)
      if (c.indexed_at >= kept->indexed_at) kept = &c;  // in input order: later inputs win ties
    MergeConflict conflict{path, version_of(*kept, names), {}};
    for (const Candidate& c : candidates) {
      if (&c != kept && c.input != 0) ++summary.older;
      if (c.hash != kept->hash) conflict.others.push_back(version_of(c, names));
    }
    if (!conflict.others.empty()) summary.conflicts.push_back(std::move(conflict));
    ++plan.total;
    if (kept->input == 0) {
      ++summary.unchanged;
      continue;
    }
    plan.paths[kept->input].push_back(path);
    if (candidates.front().input == 0 && candidates.front().indexed_at == kept->indexed_at)
      plan.tie_with_target[path] = true;
  }
  return plan;
}

// Writes the kept rows of one shard in batches; rows byte-identical to the
// target's are not rewritten.
void copy_rows(const Database& shard, const std::vector<std::string>& paths, const Plan& plan, Database& target,
               const MergeOptions& options, MergeSummary& summary,
               const std::function<void(std::size_t, std::size_t)>& progress) {
  const std::size_t batch = std::max<std::size_t>(options.batch, 1);
  for (std::size_t begin = 0; begin < paths.size(); begin += batch) {
    const std::vector<std::string> some(paths.begin() + std::ptrdiff_t(begin),
                                        paths.begin() + std::ptrdiff_t(std::min(paths.size(), begin + batch)));
    std::vector<ModelRecord> rows = shard.records_of(some);
    std::vector<std::string> ties;
    for (const std::string& p : some)
      if (plan.tie_with_target.count(p)) ties.push_back(p);
    std::map<std::string, ModelRecord> stored;
    for (ModelRecord& r : target.records_of(ties)) stored.emplace(r.path, std::move(r));
    const std::size_t before = rows.size();
    rows.erase(std::remove_if(rows.begin(), rows.end(),
                              [&](const ModelRecord& r) {
                                auto it = stored.find(r.path);
                                return it != stored.end() && identical(it->second, r);
                              }),
               rows.end());
    summary.unchanged += before - rows.size();
    if (!rows.empty()) target.put_all(rows, /*keep_times=*/true);
    summary.written += rows.size();
    if (progress) progress(summary.written + summary.unchanged, plan.total);
  }
}

}  // namespace

MergeSummary merge_databases(const fs::path& target, std::span<const fs::path> shards, const MergeOptions& options,
                             const std::function<void(std::size_t, std::size_t)>& progress) {
  const std::vector<Database> dbs = open_shards(target, shards);
  std::optional<Database> existing = open_target(target, dbs.front());
  MergeSummary summary;
  summary.shards = dbs.size();
  std::vector<std::string> names{target.string()};
  Versions versions;
  if (existing) add_versions(versions, existing->stored_files(false), 0, *existing, &summary);
  existing.reset();
  for (std::size_t i = 0; i < dbs.size(); ++i) {
    names.push_back(dbs[i].path().string());
    const std::map<std::string, StoredFile> files = dbs[i].stored_files(/*verify_blobs=*/true);
    summary.rows += files.size();
    add_versions(versions, files, i + 1, dbs[i], &summary);
  }
  const Plan plan = plan_merge(versions, names, summary);
  if (progress) progress(summary.unchanged, plan.total);
  const bool nothing_to_write =
      std::all_of(plan.paths.begin(), plan.paths.end(), [](const auto& p) { return p.empty(); });
  std::error_code ec;
  if (nothing_to_write && fs::exists(target, ec)) return summary;
  Database out = Database::open_for_writing(target, dbs.front().params(), false);
  for (std::size_t i = 0; i < dbs.size(); ++i)
    copy_rows(dbs[i], plan.paths[i + 1], plan, out, options, summary, progress);
  return summary;
}

}  // namespace topomatch
