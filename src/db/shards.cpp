#include "db/shards.h"

#include <fmt/format.h>

#include <algorithm>
#include <numeric>
#include <string_view>
#include <system_error>

#include "common/error.h"

namespace topomatch {

namespace fs = std::filesystem;

DatabaseSet DatabaseSet::open(std::span<const fs::path> paths, OpenCheck check) {
  if (paths.empty()) throw InputError("no database given");
  std::vector<Database> dbs;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      std::error_code ec;
      if (paths[j] == paths[i] || fs::equivalent(paths[j], paths[i], ec))
        throw InputError(fmt::format("{}: given twice as a database", paths[i].string()));
    }
    dbs.push_back(Database::open(paths[i], check));
    if (dbs.back().params() != dbs.front().params())
      throw DatabaseError(fmt::format(
          "{}: built with other parameters than {} ({}); databases searched together need the same parameters",
          paths[i].string(), paths.front().string(),
          first_params_difference(dbs.back().params(), dbs.front().params())));
  }
  return DatabaseSet(std::move(dbs));
}

std::string DatabaseSet::label() const {
  std::string out;
  for (const Database& db : dbs_) out += (out.empty() ? "" : " + ") + db.path().string();
  return out;
}

namespace {

// Throws if two entries (of different databases: paths are unique in one) share a path.
void require_unique_paths(const std::vector<Entry>& entries, const std::vector<std::uint32_t>& shard,
                          const DatabaseSet& set) {
  std::vector<std::size_t> by_path(entries.size());
  std::iota(by_path.begin(), by_path.end(), std::size_t(0));
  std::sort(by_path.begin(), by_path.end(),
            [&](std::size_t a, std::size_t b) { return entries[a].path < entries[b].path; });
  for (std::size_t k = 1; k < by_path.size(); ++k) {
    const std::size_t a = by_path[k - 1], b = by_path[k];
    if (entries[a].path == entries[b].path)
      throw DatabaseError(fmt::format(
          "{} is in two databases searched together ({} and {}); merge them with `topomatch db merge`, which keeps "
          "the newest row",
          entries[a].path, set.database(shard[a]).path().string(), set.database(shard[b]).path().string()));
  }
}

}  // namespace

std::vector<Entry> DatabaseSet::load_entries(Descriptor descriptor, std::size_t* missing, bool with_mrgs,
                                             std::vector<std::uint32_t>* shard_of) const {
  std::vector<Entry> all;
  std::vector<std::uint32_t> shard;
  std::size_t lacking = 0;
  for (std::size_t i = 0; i < dbs_.size(); ++i) {
    std::size_t m = 0;
    std::vector<Entry> some = dbs_[i].load_entries(descriptor, &m, with_mrgs);
    lacking += m;
    shard.insert(shard.end(), some.size(), std::uint32_t(i));
    all.insert(all.end(), std::make_move_iterator(some.begin()), std::make_move_iterator(some.end()));
  }
  if (missing) *missing = lacking;
  if (dbs_.size() > 1) {
    require_unique_paths(all, shard, *this);
    std::vector<std::size_t> order(all.size());
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return all[a].name != all[b].name ? all[a].name < all[b].name : all[a].path < all[b].path;
    });
    std::vector<Entry> sorted;
    std::vector<std::uint32_t> sorted_shard;
    sorted.reserve(all.size());
    sorted_shard.reserve(all.size());
    for (std::size_t i : order) {
      sorted.push_back(std::move(all[i]));
      sorted_shard.push_back(shard[i]);
    }
    all = std::move(sorted);
    shard = std::move(sorted_shard);
  }
  if (shard_of) *shard_of = std::move(shard);
  return all;
}

PackedMrg DatabaseSet::fetch_packed_mrg(const Entry& entry, std::uint32_t shard) const {
  return dbs_.at(shard).fetch_packed_mrg(entry);
}

DatabaseSet::ReadSnapshot::ReadSnapshot(const DatabaseSet& set) {
  for (const Database& db : set.dbs_) snapshots_.push_back(std::make_unique<Database::ReadSnapshot>(db));
}

}  // namespace topomatch
