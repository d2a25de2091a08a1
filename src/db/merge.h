#pragma once
// Merging database shards (`topomatch db merge SHARD... --db FILE`): shards
// written by separate writers (one per worker or batch of a distributed
// index run) combined into one database. Rules and crash safety:
// docs/database.md, "Shards".

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace topomatch {

struct MergeOptions {
  /// Rows committed per transaction: a killed merge keeps the batches
  /// committed and a rerun writes the rest. At least 1.
  std::size_t batch = 256;
};

/// One stored version of a path: the database holding it, its content hash
/// and ModelRecord::indexed_at.
struct RowVersion {
  std::string database;
  std::string hash;
  std::int64_t indexed_at = 0;
};

/// A path stored with different content hashes in the inputs (the target
/// counts as an input): the version kept and the others.
struct MergeConflict {
  std::string path;
  RowVersion kept;
  std::vector<RowVersion> others;
};

/// A shard row whose blobs fail their checks (checksums, counts, the shard's
/// MRG parameters): not copied.
struct DamagedRow {
  std::string database;
  std::string path;
};

struct MergeSummary {
  std::size_t shards = 0;
  std::size_t rows = 0;                  ///< rows read from the shards
  std::size_t written = 0;               ///< rows written into the target (new paths or newer versions)
  std::size_t unchanged = 0;             ///< paths whose kept version is the target's row already, byte for byte
  std::size_t older = 0;                 ///< shard rows not kept: an input holds a newer version of their path
  std::vector<MergeConflict> conflicts;  ///< by path
  std::vector<DamagedRow> damaged;       ///< by shard, then path
};

/// Merges the rows of `shards` into the database `target` (created if it
/// does not exist). Keeps, per path, the row with the greatest indexed_at
/// among the target's and the shards'; equal times go to the input given
/// later (the target first, then the shards in order). Rows are copied as
/// stored (blobs, search index rows, build_ms, indexed_at), so merging a
/// shard again changes nothing. Everything is checked before anything is
/// written: each input opens (Database::open, whole-file check), has
/// database_schema_version, and the same parameters as the first shard;
/// otherwise throws DatabaseError naming the file and the first differing
/// parameter. Damaged shard rows are left out and listed. Writes in
/// transactions of options.batch rows. `progress(done, total)` gets rows
/// written or found unchanged, on the calling thread.
MergeSummary merge_databases(const std::filesystem::path& target, std::span<const std::filesystem::path> shards,
                             const MergeOptions& options = {},
                             const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace topomatch
