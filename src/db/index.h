#pragma once
// Building a database from mesh files (`topomatch index`): walk the inputs,
// build descriptors in parallel, commit each model from one writer thread in
// its own transaction (docs/database.md, crash safety).

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "db/database.h"
#include "descriptors/d2.h"
#include "reeb/pipeline.h"

namespace topomatch {

struct IndexOptions {
  PipelineOptions pipeline;  ///< keep_parts is ignored: the database stores MRGs without parts
  D2Options d2;
  bool build_mrg = true;
  bool build_d2 = true;
};

/// The parameters recorded in the database for these options.
DatabaseParams database_params(const IndexOptions& options);

/// A model's name: its file name without any extension ("17.off.gz" -> "17").
std::string model_name(const std::filesystem::path& path);

/// True if the file name ends in a mesh extension load_mesh reads, optionally
/// followed by .gz (".off", ".PLY.gz", ".dae", ...).
bool has_mesh_extension(const std::filesystem::path& path);

/// The files to index: each input file as given (whatever its extension),
/// and every file with a mesh extension under each input folder
/// (recursively, following no symlinked folders). Absolute, normalised,
/// sorted, without duplicates. Throws InputError naming an input that does
/// not exist.
std::vector<std::filesystem::path> collect_model_files(const std::vector<std::filesystem::path>& inputs);

struct IndexFailure {
  std::string path;
  std::string error;
};

struct IndexSummary {
  std::size_t total = 0;
  std::size_t indexed = 0;   ///< built and committed (new or changed files, or earlier failures retried)
  std::size_t skipped = 0;   ///< same path and hash already stored with every requested descriptor
  std::size_t failed = 0;    ///< recorded with their error
  std::size_t repaired = 0;  ///< of `indexed`: unchanged files whose stored blobs were damaged (checksum), rebuilt
  std::vector<IndexFailure> failures;  ///< in file order
};

/// One file's work, as index_files plans it from the stored rows
/// (plan_index): build the file unless an unchanged row makes it a skip.
struct IndexTask {
  std::filesystem::path file;
  /// Hash of the stored row when it is ok and holds every requested
  /// descriptor (and its search index): the file is skipped if its hash is
  /// still this one. Empty: always built.
  std::string stored_hash;
  /// That row's blobs fail their checks: an unchanged file is rebuilt and counted as repaired.
  bool damaged = false;
};

/// The tasks of `files` against the rows of `db` (Database::stored_files(true)),
/// in file order. Throws DatabaseError if db's params are not database_params(options).
std::vector<IndexTask> plan_index(const Database& db, const std::vector<std::filesystem::path>& files,
                                  const IndexOptions& options);

/// What running one task gave: a skip, or a record to commit.
struct IndexOutcome {
  bool skipped = false;   ///< unchanged and intact: nothing to write
  bool repaired = false;  ///< unchanged but damaged: `record` rebuilds it
  ModelRecord record;     ///< build_record's; only path and name when skipped
};

/// Hashes task.file and, unless it is unchanged and intact, builds its
/// record (build_record). Pure: reads only the file; never throws for a bad
/// file (a file unreadable now is built, to record its error).
IndexOutcome run_index_task(const IndexTask& task, const IndexOptions& options);

/// Writes an outcome to `db` (one transaction; nothing for a skip) and counts
/// it in `summary` (indexed, skipped, failed with its failure appended,
/// repaired); summary.total is the caller's. Throws DatabaseError if writing fails.
void commit_outcome(Database& db, const IndexOutcome& outcome, IndexSummary& summary);

/// The record of a file whose build never returned (its worker crashed,
/// hung past a time limit or ran out of memory): status failed with `error`.
ModelRecord failed_record(const std::filesystem::path& file, const std::string& error);

/// Checks a record built elsewhere before it is committed to a database with
/// `params`: its MRG blob decodes with those MRG parameters, its D2 blob
/// decodes, its search index blobs pass their checksums and an ok record
/// has what `options` asks for. Throws InputError naming the record's path.
void check_record(const ModelRecord& record, const DatabaseParams& params, const IndexOptions& options);

/// Indexes `files` (from collect_model_files) into `db`, whose params must be
/// database_params(options). Descriptors are built in parallel (oneTBB); the
/// calling thread writes each result in its own transaction as it arrives,
/// so a killed run loses only models still being built. A file that fails
/// is recorded with status failed and its error, and the run goes on.
/// Unchanged files are skipped unless a stored blob fails its checks
/// (Database::stored_files(true)): those are rebuilt and counted in
/// `repaired`. The same steps as a distributed run: plan_index, then
/// run_index_task per file in parallel, commit_outcome per result. `progress(done, total)` is called on the calling
/// thread after each file. Throws DatabaseError if writing fails (work in flight is abandoned).
IndexSummary index_files(Database& db, const std::vector<std::filesystem::path>& files, const IndexOptions& options,
                         const std::function<void(std::size_t, std::size_t)>& progress = {});

/// The record index_files would write for one file (no database involved).
/// Never throws for a bad file: the record then has ok == false.
ModelRecord build_record(const std::filesystem::path& file, const IndexOptions& options);

}  // namespace topomatch
