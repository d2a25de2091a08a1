#pragma once
// The shape database: one SQLite file holding, per model, its name, source
// path, content hash, mesh statistics, descriptor blobs (MRG without parts,
// D2) and status, plus a meta table with the build parameters. Schema,
// versioning and crash safety: docs/database.md.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "db/search.h"
#include "descriptors/d2.h"
#include "descriptors/descriptor.h"
#include "reeb/mrg.h"

namespace topomatch {

/// PRAGMA application_id of every topomatch database ("TpMa").
inline constexpr std::int32_t database_application_id = 0x54704d61;
/// PRAGMA user_version: the schema version written. Version 1 (without the
/// search index) is still read, and upgraded in place by open_for_writing.
inline constexpr std::int32_t database_schema_version = 2;
/// File name used when --db is omitted.
inline constexpr const char* default_database_name = "topomatch.db";

/// Parameters every descriptor in one database was built with.
struct DatabaseParams {
  MrgParams mrg;
  D2Options d2;
  friend bool operator==(const DatabaseParams&, const DatabaseParams&) = default;
};

/// Human-readable form of the parameters, for messages and `--json`.
std::string describe(const DatabaseParams& params);

/// "<key> <a> vs <b>" for the first parameter in which `a` and `b` differ
/// (MRG parameters by their JSON key, then "d2.pairs", "d2.bins",
/// "d2.max_ratio", "d2.seed"), "" if they are equal.
std::string first_params_difference(const DatabaseParams& a, const DatabaseParams& b);

/// One row of the models table.
struct ModelRecord {
  std::string path;  ///< absolute, normalised; unique
  std::string name;  ///< file name without its extensions
  std::string hash;  ///< SHA-256 (hex) of the file's bytes
  std::uint64_t size = 0;
  bool ok = false;  ///< false: building failed, `error` says why
  std::string error;
  MeshStats stats;  ///< zero when failed
  std::uint64_t rnodes = 0;
  std::vector<std::byte> mrg;    ///< encode_mrg(mrg, false), empty if not built
  std::vector<std::uint8_t> d2;  ///< encode_d2, empty if not built
  double build_ms = 0;           ///< wall time of the build (not compared by equality)
  /// When the row was committed: microseconds since the Unix epoch (UTC) by
  /// the writer's clock; 0 for rows written before the column existed.
  /// Database::put sets it; merge_databases keeps the newest row per path by it.
  std::int64_t indexed_at = 0;
  /// The search index of the MRG (db/index.h's add_search_index, tables
  /// search_sums and search_mrg): CompactRangeSums::bytes and
  /// PackedMrg::bytes, each with a CRC32 trailer; empty without an MRG.
  std::vector<std::byte> search_sums, search_mrg;
};

/// What index needs to decide whether a file must be rebuilt.
struct StoredFile {
  std::string hash;
  bool ok = false;
  bool has_mrg = false;
  bool has_d2 = false;
  /// The MRG has its search index rows (false for rows of schema version 1:
  /// index builds them again).
  bool indexed = false;
  /// A stored blob fails its checksum or its checks (filled only by
  /// stored_files(true)); the row must be rebuilt.
  bool damaged = false;
  std::int64_t indexed_at = 0;  ///< ModelRecord::indexed_at of the row
};

/// How much of an existing file Database::open checks with SQLite's
/// quick_check before reading it.
enum class OpenCheck {
  whole_file,    ///< every b-tree (the default)
  search_index,  ///< the meta and search_sums tables only (a cold search): the
                 ///< packed MRGs it then reads carry their own CRC32, and SQLite
                 ///< reports any damaged page it reads as corrupt
};

/// An open database. Not thread-safe: use one Database per thread.
class Database {
public:
  /// Opens an existing database for reading (search, matrix, eval). The file
  /// is first opened read-only and checked (SQLite integrity quick check,
  /// application id, schema version, tables, meta); it is never modified.
  /// Throws DatabaseError naming the file if it is missing, not a topomatch
  /// database, corrupt, or of another schema version.
  static Database open(const std::filesystem::path& path, OpenCheck check = OpenCheck::whole_file);

  /// Opens for indexing, creating the file if it does not exist (or is an
  /// empty SQLite database: no schema at all). An existing file is checked
  /// read-only exactly as open() does before anything is written. If its
  /// parameters differ from `params`, throws DatabaseError explaining the
  /// difference unless `rebuild`, in which case every model row is deleted
  /// and the new parameters recorded (one transaction). WAL mode,
  /// synchronous=FULL: each put() is durable once it returns.
  static Database open_for_writing(const std::filesystem::path& path, const DatabaseParams& params, bool rebuild);

  Database(Database&&) noexcept;
  Database& operator=(Database&&) noexcept;
  ~Database();

  const std::filesystem::path& path() const { return path_; }
  const DatabaseParams& params() const { return params_; }
  /// The schema version of the file as opened (1 or database_schema_version).
  std::int32_t schema_version() const;

  /// path -> state of every stored row. With `verify_blobs`, every stored
  /// blob of an ok row is decoded (checksums, counts, the database's MRG
  /// parameters) and StoredFile::damaged set where that fails.
  std::map<std::string, StoredFile> stored_files(bool verify_blobs = false) const;
  /// Inserts or replaces the row of record.path, in its own transaction,
  /// stamped with the current time (ModelRecord::indexed_at).
  void put(const ModelRecord& record);
  /// Inserts or replaces many rows in one transaction (bulk loading, bench,
  /// merging), all stamped with the current time unless `keep_times`: then
  /// each keeps its record's indexed_at (rows copied from another database).
  void put_all(const std::vector<ModelRecord>& records, bool keep_times = false);
  /// Every row ordered by path; blobs included if `with_blobs`.
  std::vector<ModelRecord> records(bool with_blobs = true) const;
  /// The rows of `paths` with their blobs and search index rows, in the
  /// order given; a path without a row is left out.
  std::vector<ModelRecord> records_of(const std::vector<std::string>& paths) const;
  std::size_t count() const;
  /// Deletes the rows of `paths` in one transaction (all or none; other rows
  /// are untouched); returns how many of them existed. Opened for writing.
  std::size_t remove(const std::vector<std::string>& paths);
  /// Sets the name of the row of `path`, in its own transaction. Throws
  /// DatabaseError if no row has that path. Opened for writing.
  void rename(const std::string& path, const std::string& name);

  /// The rows a search reads (status ok and holding `descriptor`), ordered by
  /// (name, path), read in one transaction so that a concurrent index run is
  /// seen at one instant. Only name, path and the descriptor are filled: for
  /// the MRG of an indexed row, search_sums (and search_mrg if
  /// `with_packed`), else the mrg or d2 blob. Models lacking the descriptor
  /// are counted in *missing (if given) and left out.
  std::vector<ModelRecord> searchable(Descriptor descriptor, bool with_packed, std::size_t* missing = nullptr) const;
  /// While alive, every read of this Database sees the database as of one
  /// commit (one SQLite read transaction), e.g. a cold search's sums and the
  /// packed MRGs it fetches afterwards. Not with writes.
  class ReadSnapshot {
  public:
    explicit ReadSnapshot(const Database& db);
    ReadSnapshot(const ReadSnapshot&) = delete;
    ReadSnapshot& operator=(const ReadSnapshot&) = delete;
    ~ReadSnapshot();

  private:
    const Database* db_;
  };

  /// The stored search_mrg blob of the model at `path`; empty if none.
  std::vector<std::byte> stored_packed_mrg(const std::string& path) const;

  /// The searchable entries built from searchable() (db/entries.cpp): blobs
  /// checked and decoded in parallel. With `with_mrgs` false, entries of
  /// indexed rows hold only their sums (their MRGs are fetched by
  /// fetch_packed_mrg). Throws DatabaseError naming the file and model if a
  /// blob is damaged.
  std::vector<Entry> load_entries(Descriptor descriptor, std::size_t* missing = nullptr, bool with_mrgs = true) const;
  /// The packed MRG of `entry` (of load_entries without MRGs), from the index
  /// table. Throws DatabaseError naming the model if it is missing or damaged.
  PackedMrg fetch_packed_mrg(const Entry& entry) const;

  struct Impl;

private:
  Database(std::filesystem::path path, std::unique_ptr<Impl> impl, DatabaseParams params);
  std::string select_rows_sql() const;
  void add_index_rows(std::vector<ModelRecord>& rows) const;
  std::filesystem::path path_;
  std::unique_ptr<Impl> impl_;
  DatabaseParams params_;
};

}  // namespace topomatch
