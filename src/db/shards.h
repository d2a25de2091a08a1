#pragma once
// Several databases read as one (the shards of one collection, written by
// separate writers): `search`, `serve`, `matrix` and `eval` over `--db A
// --db B ...` see the union of their models as if it were one database
// (docs/database.md, "Shards").

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "db/database.h"
#include "db/search.h"

namespace topomatch {

/// Open databases with the same parameters. Not thread-safe (as Database).
class DatabaseSet {
public:
  /// Opens every file with Database::open(path, check). Throws InputError if
  /// `paths` is empty or names one file twice, DatabaseError as
  /// Database::open, or naming a file built with other parameters than the
  /// first (and the first differing parameter).
  static DatabaseSet open(std::span<const std::filesystem::path> paths, OpenCheck check = OpenCheck::whole_file);

  std::size_t size() const { return dbs_.size(); }
  const Database& database(std::size_t i) const { return dbs_[i]; }
  /// The parameters of every database of the set.
  const DatabaseParams& params() const { return dbs_.front().params(); }
  /// "a.db" for one database, "a.db + b.db + ..." for several (messages).
  std::string label() const;

  /// Database::load_entries of every database, merged in (name, path) order:
  /// the order one database holding all their rows would give, so that a
  /// search's hits (ties included) are those of that database. `shard_of`
  /// (if given) receives the database index of each entry. Throws
  /// DatabaseError as load_entries, or naming a path held by two of the
  /// databases (merge them with `topomatch db merge`, which keeps the newest).
  std::vector<Entry> load_entries(Descriptor descriptor, std::size_t* missing = nullptr, bool with_mrgs = true,
                                  std::vector<std::uint32_t>* shard_of = nullptr) const;

  /// Database::fetch_packed_mrg of `entry` from the database `shard`.
  PackedMrg fetch_packed_mrg(const Entry& entry, std::uint32_t shard) const;

  /// Every database read at one commit each while alive (Database::ReadSnapshot).
  class ReadSnapshot {
  public:
    explicit ReadSnapshot(const DatabaseSet& set);

  private:
    std::vector<std::unique_ptr<Database::ReadSnapshot>> snapshots_;
  };

private:
  explicit DatabaseSet(std::vector<Database> dbs) : dbs_(std::move(dbs)) {}
  std::vector<Database> dbs_;
};

}  // namespace topomatch
