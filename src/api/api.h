#pragma once
// The library's front door: one free function per task that a front end (the
// command line, an HTTP search service, a Python module) offers. Each takes
// plain inputs and an Options struct whose defaults are the paper's (the
// recommended configuration is db/preset.h's preset_configuration("topomatch")), returns
// values, and throws InputError (bad input: names the file and the reason) or
// DatabaseError (common/error.h). A front end only parses its input, calls one
// of these and prints the result (JSON forms: api/json.h).
//
// Layer: above render, db and match; below the front ends (docs/design.md).

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "api/truth.h"
#include "common/timer.h"
#include "db/benchmark.h"
#include "db/database.h"
#include "db/eval.h"
#include "db/index.h"
#include "db/matrix.h"
#include "db/merge.h"
#include "db/search.h"
#include "db/shards.h"
#include "match/correspond.h"
#include "match/match.h"
#include "mesh/mesh.h"
#include "reeb/mrg.h"
#include "reeb/pipeline.h"
#include "reeb/summary.h"
#include "render/image.h"
#include "render/plot.h"
#include "render/render.h"

namespace topomatch::api {

/// progress(done, total). Where a function runs in parallel it says whether
/// the callback may be called from worker threads.
using ProgressFn = std::function<void(std::size_t done, std::size_t total)>;

// ---------------------------------------------------------------- models

/// The MRG of a mesh file (any supported format, optionally .gz) with the
/// mesh it describes (PipelineResult). Same as reeb's build_mrg_from_file.
PipelineResult build_model(const std::filesystem::path& mesh_file, const PipelineOptions& options = {});

/// The mesh at `path` as read (mesh/io.h's load_mesh: any supported format,
/// optionally .gz), before cleaning. Throws InputError naming the file.
TriMesh read_mesh(const std::filesystem::path& path);

/// An MRG file (binary .tmrg or JSON, detected from its content: reeb/mrg_io.h's
/// load_mrg). Throws InputError naming the file.
Mrg read_mrg(const std::filesystem::path& path);

/// Writes `mrg` to `path`: JSON if the extension is .json, else binary .tmrg
/// (reeb/mrg_io.h's save_mrg), with part data if `with_parts` and it has any.
void write_mrg(const std::filesystem::path& path, const Mrg& mrg, bool with_parts = true);

/// A mesh from arrays: `xyz` holds 3 coordinates per vertex, `triangles` 3
/// vertex indices per triangle. Throws InputError ("mesh arrays: ...") if a
/// size is not a multiple of 3, a coordinate is not finite or an index is out
/// of range.
TriMesh mesh_from_arrays(std::span<const double> xyz, std::span<const std::uint32_t> triangles);

/// The MRG of a mesh given as arrays: `xyz` holds 3 coordinates per vertex,
/// `triangles` 3 vertex indices per triangle. Throws InputError if a size is
/// not a multiple of 3, an index is out of range, or the mesh has no usable
/// triangle.
PipelineResult build_model(std::span<const double> xyz, std::span<const std::uint32_t> triangles,
                           const PipelineOptions& options = {});

/// The MRG of `path`: read if it is an MRG file (is_mrg_file), otherwise
/// built from the mesh with `options`.
Mrg load_model(const std::string& path, const PipelineOptions& options = {});

/// load_model of every path, in parallel. If any fails, throws InputError with
/// the message of the first failing path (in input order). `progress` is
/// called from worker threads with the number of models finished.
std::vector<Mrg> load_models(std::span<const std::string> paths, const PipelineOptions& options = {},
                             const ProgressFn& progress = {});

/// What `topomatch info` reports about one model.
struct ModelInfo {
  Mrg mrg;
  std::vector<LevelSummary> levels;  ///< level_summaries(mrg)
  StageTimes times;                  ///< load (MRG file) or the pipeline's stages, then "total"
};

/// The model of `path` (MRG file or mesh, as load_model) with its level
/// summaries and the time of each stage.
ModelInfo model_info(const std::string& path, const PipelineOptions& options = {});

// ---------------------------------------------------------------- comparing

/// SIM of two models with the matched R-node pairs (section 5).
MatchResult compare(const Mrg& a, const Mrg& b, const MatchOptions& options = {});

/// Two meshes' MRGs (with the meshes they describe), their matching and
/// corresponding parts (section 6.1: the triangles of matched finest nodes).
struct PartComparison {
  PipelineResult a, b;
  MatchResult match;
  std::vector<PartPair> parts;
  TriMesh input_a, input_b;  ///< the meshes as read or given (api/parts.h maps parts onto them)
};

/// SIM of two mesh files with their corresponding parts (MRGs built with
/// parts, whatever pipeline.keep_parts says). The SIM is that of compare()
/// on the same files and options, bit for bit.
PartComparison compare_parts(const std::filesystem::path& a, const std::filesystem::path& b,
                             const PipelineOptions& pipeline = {}, const MatchOptions& match = {});
/// The same for meshes in memory (errors name "mesh a" / "mesh b").
PartComparison compare_parts(TriMesh a, TriMesh b, const PipelineOptions& pipeline = {},
                             const MatchOptions& match = {});

/// Two mesh files' MRGs (built with parts), their matching and its
/// correspondence accuracy against the truth `map` (a vertex map file from A's
/// vertices to B's, api/truth.h). Throws InputError naming the file if an input
/// is an MRG file (the truth needs the meshes), cannot be read, or the map is
/// malformed or does not fit the meshes.
struct TruthComparison {
  PipelineResult a, b;
  MatchResult match;
  CorrespondenceAccuracy accuracy;
};
TruthComparison compare_with_truth(const std::filesystem::path& a, const std::filesystem::path& b,
                                   const std::filesystem::path& map, const PipelineOptions& pipeline = {},
                                   const MatchOptions& match = {});

/// The model names (db/index.h's model_name) of `inputs`, in order. Throws
/// InputError naming both files if two inputs have the same name (a matrix
/// row is named by it), before any work is done.
std::vector<std::string> unique_model_names(const std::vector<std::string>& inputs);

/// The similarity matrix of `mrgs` (each unordered pair matched once, in
/// parallel); row and column i are named names[i]. Throws InputError if the
/// sizes differ, two MRGs cannot be compared (check_comparable: rnum, scalar
/// function) or an MRG is malformed (naming whats[i] if given, else names[i]).
SimilarityMatrix compare_all(std::span<const Mrg> mrgs, const std::vector<std::string>& names,
                             const MatchOptions& options = {}, const std::vector<std::string>& whats = {});

// ---------------------------------------------------------------- building a database

/// Adds the mesh files among `inputs` (files as given, folders searched
/// recursively: db/index.h's collect_model_files) to the database at
/// `database`, created if needed; with `rebuild`, a database made with other
/// parameters is emptied first. `progress` gets files done, on the calling thread.
IndexSummary index_database(const std::filesystem::path& database, const std::vector<std::filesystem::path>& inputs,
                            const IndexOptions& options = {}, bool rebuild = false, const ProgressFn& progress = {});

/// index_database in steps, for a driver that builds models elsewhere (the
/// Python module's topomatch.distributed, docs/scale.md): the driver opens
/// the database, plans the files' tasks, ships each task to a worker that
/// calls build_index_result, and commits each result as it arrives. The
/// skip and repair rules, the checks and the counts are index_files'.
/// Not thread-safe: one writer.
class IndexSession {
public:
  /// Opens (or creates) the database for writing, as index_database does.
  IndexSession(const std::filesystem::path& database, const IndexOptions& options, bool rebuild);
  /// The tasks of the mesh files among `inputs` (collect_model_files), in
  /// path order; summary().total becomes their count.
  std::vector<IndexTask> plan(const std::vector<std::filesystem::path>& inputs);
  /// Decodes a result of build_index_result, checks it (check_record) and
  /// commits it. Returns the outcome (blobs included). Throws InputError if
  /// the bytes are damaged or were built with other options (nothing is
  /// written), DatabaseError if writing fails.
  IndexOutcome commit(std::span<const std::byte> result);
  /// Records `file` as failed with `error` (its build never returned).
  void commit_failure(const std::filesystem::path& file, const std::string& error);
  /// The counts so far; failures in path order.
  IndexSummary summary() const;
  const std::filesystem::path& path() const { return db_.path(); }

private:
  Database db_;
  IndexOptions options_;
  IndexSummary summary_;
};

/// A worker's half of IndexSession: run_index_task (db/index.h), encoded
/// (db/outcome_io.h's encode_index_outcome). Never throws for a bad file.
std::vector<std::byte> build_index_result(const IndexTask& task, const IndexOptions& options);

// ---------------------------------------------------------------- managing a database

/// Every row of the database (without blobs), ordered by path.
std::vector<ModelRecord> database_models(const std::filesystem::path& database);

/// Removes the models named by `items` (each a model's path, or a name held
/// by exactly one model) in one transaction; returns their paths. Throws
/// InputError before changing anything if an item matches no model or a name
/// matches several (listing their paths).
std::vector<std::string> remove_models(const std::filesystem::path& database, const std::vector<std::string>& items);

/// Renames the model named by `item` (as remove_models) to `name`, which must
/// be non-empty, hold no tab or newline and not be another model's name
/// (matrix rows and .cla ids are names). Returns the model's path.
std::string rename_model(const std::filesystem::path& database, const std::string& item, const std::string& name);

/// Merges database shards into `database` (db/merge.h's merge_databases:
/// newest row per path, conflicts and damaged rows listed, nothing written
/// unless every shard has the target's schema version and parameters).
/// `progress` gets rows done, on the calling thread.
MergeSummary merge_shards(const std::filesystem::path& database, const std::vector<std::filesystem::path>& shards,
                          const ProgressFn& progress = {});

// ---------------------------------------------------------------- searching a database

struct DatabaseSearchOptions {
  std::filesystem::path database = default_database_name;
  /// More databases searched together with `database` as one (shards of a
  /// collection, db/shards.h: same parameters, no path in two of them).
  std::vector<std::filesystem::path> more_databases;
  Descriptor descriptor = Descriptor::mrg;
  SearchOptions search;  ///< k, pruning by the SIM upper bound, matcher options
};

/// A finished search: the entries searched, the hits (indices into entries)
/// and where the time went.
struct DatabaseSearch {
  std::vector<Entry> entries;
  std::size_t models_without_descriptor = 0;
  std::string query_label;  ///< the file path, or "name (path)" for a model of the database
  MrgParams mrg_params;     ///< the database's MRG parameters (the query's MRG was built with them)
  SearchResult result;
  double load_ms = 0, query_ms = 0, search_ms = 0;
  std::vector<std::string> databases;   ///< the files searched, in the order given
  std::vector<std::uint32_t> shard_of;  ///< entries.size(): the index in `databases` holding each entry

  const Entry& entry(const SearchHit& hit) const { return entries[hit.entry]; }
  const std::string& database_of(const SearchHit& hit) const { return databases[shard_of[hit.entry]]; }
};

/// options.database followed by options.more_databases.
std::vector<std::filesystem::path> database_files(const DatabaseSearchOptions& options);

/// Top-k of a query given as text: a mesh file, an MRG file or the name of a
/// model in the database (db/query.h's resolve_query).
DatabaseSearch search_database(const std::string& query, const DatabaseSearchOptions& options = {});
/// Top-k of an MRG built with the database's parameters (InputError otherwise).
DatabaseSearch search_database(const Mrg& query, const DatabaseSearchOptions& options = {});
/// Top-k of a mesh: its descriptor is built with the database's parameters.
DatabaseSearch search_database(const TriMesh& query, const DatabaseSearchOptions& options = {});

// ---------------------------------------------------------------- a resident database (services)

/// What identifies one state of a database file: modification time and size
/// of the file and of its write-ahead log ("-wal"). An index run that commits
/// changes one of them; reading never does. Missing files count as 0.
struct DatabaseVersion {
  std::int64_t db_mtime_ns = 0, db_size = 0, wal_mtime_ns = 0, wal_size = 0;
  friend bool operator==(const DatabaseVersion&, const DatabaseVersion&) = default;
};

/// The current DatabaseVersion of the file at `path` (never throws).
DatabaseVersion database_version(const std::filesystem::path& path);

/// One model of a resident database: the statistics of its row.
struct ModelSummary {
  MeshStats stats;
  std::uint64_t rnodes = 0;
  std::uint64_t size = 0;  ///< bytes of the source file
  double build_ms = 0;
};

/// A database read once and kept in memory, for a long-running front end
/// (an HTTP service). Immutable once built: share it by shared_ptr, so that a
/// search keeps the snapshot it started with while a newer one replaces it.
struct ResidentDatabase {
  std::vector<std::filesystem::path> paths;  ///< one database, or the shards read as one (db/shards.h)
  DatabaseParams params;
  Descriptor descriptor = Descriptor::mrg;
  std::vector<Entry> entries;           ///< DatabaseSet::load_entries order: (name, path)
  std::vector<ModelSummary> models;     ///< entries.size(), models[i] describes entries[i]
  std::vector<std::uint32_t> shard_of;  ///< entries.size(): the index in `paths` of each entry's database
  std::size_t models_without_descriptor = 0;
  /// One per path, taken after reading (a commit during the read may be seen only at the next change).
  std::vector<DatabaseVersion> versions;
  double load_ms = 0;

  /// "a.db", or "a.db + b.db" for shards (messages, JSON).
  std::string label() const;
  /// True if one of the files has changed since it was read.
  bool changed() const;
};

/// Reads the searchable entries of the database at `path` (or of the shards
/// at `paths`, as one: DatabaseSet) with their row statistics
/// (Database::open, load_entries and records, one read each). Throws
/// DatabaseError as Database::open and DatabaseSet::load_entries.
std::shared_ptr<const ResidentDatabase> open_resident_database(const std::filesystem::path& path,
                                                               Descriptor descriptor = Descriptor::mrg);
std::shared_ptr<const ResidentDatabase> open_resident_database(std::span<const std::filesystem::path> paths,
                                                               Descriptor descriptor = Descriptor::mrg);

/// A search over a resident database: the snapshot searched, the hits
/// (indices into db->entries) and where the time went (no load: the snapshot
/// was read before).
struct ResidentSearch {
  std::shared_ptr<const ResidentDatabase> db;
  std::string query_label;
  SearchResult result;
  double query_ms = 0, search_ms = 0;
};

/// The model named `name` of `db` (a name, never a file), nullptr if none.
/// Throws InputError if several models have this name.
const Entry* find_resident_model(const ResidentDatabase& db, const std::string& name);

/// Top-k of the model named `name` of `db` (db/query.h's find_model: a name,
/// never a file). Throws InputError if no model or several have this name.
ResidentSearch search_resident(std::shared_ptr<const ResidentDatabase> db, const std::string& name,
                               const SearchOptions& options = {});

/// Top-k of a mesh (e.g. uploaded) whose descriptor is built with the
/// database's parameters; `label` names it in messages. Throws what
/// query_from_mesh throws.
ResidentSearch search_resident(std::shared_ptr<const ResidentDatabase> db, const TriMesh& mesh,
                               const std::string& label, const SearchOptions& options = {});

/// The source mesh of a model, read from the path its database row records.
/// Throws InputError naming the file if it is gone or unreadable.
TriMesh model_mesh(const Entry& entry);

/// A thumbnail of a model's source mesh (render_plain in its principal axes),
/// `size` x `size` pixels, as PNG bytes. Throws InputError as model_mesh and
/// render_plain.
std::vector<std::byte> model_thumbnail(const Entry& entry, int size);

/// One side of a part comparison: a model of the database (its source file,
/// rebuilt with the database's parameters and part data) or a mesh.
struct CompareSide {
  std::string label;
  const Entry* entry = nullptr;  ///< a model of the database; or
  const TriMesh* mesh = nullptr;
};

/// SIM of two sides with their corresponding parts (section 6.1), each MRG
/// built with the parameters of `db` (so SIM equals the search's similarity
/// of the same pair). Throws InputError if a side has neither or both of
/// entry and mesh, or as build_mrg_from_mesh.
PartComparison compare_resident(const ResidentDatabase& db, const CompareSide& a, const CompareSide& b,
                                const MatchOptions& options = {});

// ---------------------------------------------------------------- matrix and evaluation

/// The entries of `dbs` holding `descriptor`, checked to have unique names
/// (matrix rows and .cla ids are names; across shards too). Throws InputError
/// naming both files of a repeated name, or if no model has the descriptor.
std::vector<Entry> entries_with_unique_names(const DatabaseSet& dbs, Descriptor descriptor);

/// All-pairs similarity of the models of a database, or of shards read as one
/// (`more_databases`, db/shards.h). `progress` gets rows finished, serialised.
SimilarityMatrix database_matrix(const std::filesystem::path& database, Descriptor descriptor,
                                 const MatchOptions& options = {}, const ProgressFn& progress = {},
                                 const std::vector<std::filesystem::path>& more_databases = {});

/// Where the similarities of an evaluation come from: a matrix TSV, or a
/// database whose all-pairs matrix is computed.
struct EvaluationOptions {
  std::filesystem::path classes;                      ///< PSB .cla classification (required)
  std::filesystem::path matrix;                       ///< matrix file (TSV, PSB .matrix, SHREC; db/benchmark.h); or
  std::optional<MatrixFormat> matrix_format;          ///< the matrix file's format; unset: read_matrix's guess
  std::filesystem::path ids;                          ///< optional name -> benchmark id file (read_id_map)
  std::filesystem::path database;                     ///< a database (exactly one of the two)
  std::vector<std::filesystem::path> more_databases;  ///< shards read with `database` as one (db/shards.h)
  Descriptor descriptor = Descriptor::mrg;            ///< with a database
  MatchOptions match;                                 ///< with a database and the MRG descriptor
  EvalOptions eval;
};

struct Evaluation {
  EvalResult result;
  std::size_t models = 0;  ///< size of the matrix evaluated
};

/// PSB retrieval statistics (db/eval.h) of a matrix or a database. Matrix
/// names that are not .cla models are matched to them by benchmark id
/// (with_benchmark_names). Throws InputError unless exactly one of matrix and
/// database is given.
Evaluation evaluate_retrieval(const EvaluationOptions& options, const ProgressFn& progress = {});

/// How a similarity matrix is written: its format (unset: by the file name,
/// matrix_format_of_name) and, for the benchmark formats (required there,
/// optional for TSV), the classification whose model order the rows follow.
struct MatrixFileOptions {
  std::optional<MatrixFormat> format;
  std::filesystem::path classes;  ///< .cla: rows in its order, named by its ids (in_benchmark_order)
  std::filesystem::path ids;      ///< optional name -> benchmark id file
};

struct MatrixFile {
  MatrixFormat format = MatrixFormat::tsv;
  std::size_t models = 0;    ///< rows written
  std::size_t left_out = 0;  ///< models of the matrix not in the classification
};

/// Writes `matrix` to `path` ("-": standard output). Throws InputError if a
/// benchmark format is asked for without a classification, or as
/// in_benchmark_order and write_matrix do.
MatrixFile write_matrix_file(const SimilarityMatrix& matrix, const std::filesystem::path& path,
                             const MatrixFileOptions& options);

/// The PR curve of `result` as "recall<TAB>precision" rows under a header,
/// written to `path`. Throws InputError naming the file if it cannot be written.
void write_pr_tsv(const EvalResult& result, const std::filesystem::path& path);

// ---------------------------------------------------------------- pictures (docs/rendering.md)

/// mu_n on a mesh with the K - 1 inner boundaries of `contours` equal ranges,
/// and the colour bar of `picture` (its title and normalisation are set from
/// pipeline.scalar_function: "mu_n" or "height_n").
Image picture_mu(const std::filesystem::path& mesh_file, std::uint32_t contours, const RenderOptions& view,
                 const PipelineOptions& pipeline = {}, ScalarPictureOptions picture = {});

/// One MRG level (0 = coarsest) over its mesh. Throws InputError before any
/// work if the level does not exist for pipeline.rnum.
Image picture_mrg(const std::filesystem::path& mesh_file, std::uint32_t level, const RenderOptions& view,
                  const PipelineOptions& pipeline = {});

/// Two meshes side by side, corresponding parts (section 6.1) in the same
/// colour, captioned with their names, SIM and the number of parts.
Image picture_parts(const std::filesystem::path& a, const std::filesystem::path& b, const RenderOptions& view,
                    const PipelineOptions& pipeline = {}, const MatchOptions& match = {});

/// A triangle's part id for render_correspondence: the index of the first
/// corresponding pair holding it (its R side if r_side), -1 if none.
std::vector<std::int32_t> part_ids(std::size_t triangles, const std::vector<PartPair>& pairs, bool r_side);

/// What a search sheet shows: the query and its results from a database
/// search or from a result list.
struct SheetPictureOptions {
  std::string query;               ///< mesh file, or (with a database) a model name
  std::filesystem::path database;  ///< search this database; or
  std::filesystem::path list;      ///< read results from a TSV of mesh paths and similarities (read_result_list)
  Descriptor descriptor = Descriptor::mrg;  ///< with a database
  MatchOptions match;                       ///< with a database and the MRG descriptor
  std::size_t k = 10;
  /// Layout; view.width and view.height give the whole picture, and
  /// thumbnail_size is chosen as the largest that fits (largest_thumbnail).
  SheetOptions sheet;
};

Image picture_sheet(const SheetPictureOptions& options);

/// Up to `k` (mesh path, similarity) rows of a TSV list; blank lines and lines
/// starting with '#' are skipped. Throws InputError naming the file and line.
std::vector<std::pair<std::string, double>> read_result_list(const std::filesystem::path& path, std::size_t k);

/// The largest thumbnail size in [16, 2048] for which a sheet of `results`
/// fits options.view.width x options.view.height. Throws InputError if none does.
int largest_thumbnail(std::size_t results, SheetOptions options);

/// A similarity matrix reordered for drawing: by class (in .cla order, then
/// model order within the class), unclassified models last by name.
struct ClassOrderedMatrix {
  std::vector<std::vector<double>> values;
  std::vector<std::string> names;
  std::vector<std::string> classes;  ///< empty without a classification; "(unclassified)" for the rest
};

ClassOrderedMatrix order_by_class(const SimilarityMatrix& matrix, const Classification* classes);

struct MatrixPictureOptions {
  std::filesystem::path matrix;    ///< a matrix file (TSV; PSB or SHREC with classes: read_matrix); or
  std::filesystem::path database;  ///< a database whose all-pairs matrix is drawn
  Descriptor descriptor = Descriptor::mrg;
  std::filesystem::path classes;  ///< optional .cla: order by class, draw dividers
  MatchOptions match;             ///< with a database and the MRG descriptor
  MatrixOptions picture;
};

Image picture_matrix(const MatrixPictureOptions& options);

/// Points of a PR curve from `topomatch eval --json` output ("pr": {"recall":
/// [...], "precision": [...]} or "pr": [{"recall": r, "precision": p}, ...])
/// or from its --pr-out TSV ("recall<TAB>precision" rows). The label is the
/// file's model name, with " (descriptor)" when the JSON names one.
PrCurve read_pr_curve(const std::filesystem::path& path);

/// PR curves of eval outputs; `labels` empty or one per input.
Image picture_pr(const std::vector<std::string>& inputs, const std::vector<std::string>& labels,
                 const PrOptions& options);

}  // namespace topomatch::api
