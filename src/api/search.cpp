// Searching a database; the all-pairs matrix; retrieval evaluation.

#include <fmt/format.h>

#include <fstream>
#include <map>

#include "api/api.h"

#include "common/error.h"
#include "common/safe_write.h"
#include "db/query.h"

namespace topomatch::api {
namespace {

template <class MakeQuery>
DatabaseSearch run_search(const DatabaseSearchOptions& options, MakeQuery make_query) {
  Stopwatch watch;
  // A cold search checks and reads the names and range sums only, and the
  // MRGs of the entries the bound keeps (docs/retrieval.md).
  const bool mrg = options.descriptor == Descriptor::mrg;
  const std::vector<std::filesystem::path> files = database_files(options);
  const DatabaseSet dbs = DatabaseSet::open(files, mrg ? OpenCheck::search_index : OpenCheck::whole_file);
  const DatabaseSet::ReadSnapshot snapshot(dbs);  // the sums and the MRGs fetched later: one commit each
  DatabaseSearch out;
  for (const std::filesystem::path& f : files) out.databases.push_back(f.string());
  out.mrg_params = dbs.params().mrg;
  out.entries = dbs.load_entries(options.descriptor, &out.models_without_descriptor, /*with_mrgs=*/!mrg, &out.shard_of);
  out.load_ms = watch.lap();
  const MrgFetch fetch = [&](std::size_t i) { return dbs.fetch_packed_mrg(out.entries[i], out.shard_of[i]); };
  const Query query = make_query(dbs, out, fetch);
  out.query_ms = watch.lap();
  out.result = mrg ? search_fetching(query, out.entries, fetch, options.search)
                   : search(query, out.entries, options.descriptor, options.search);
  out.search_ms = watch.lap();
  return out;
}

}  // namespace

std::vector<std::filesystem::path> database_files(const DatabaseSearchOptions& options) {
  std::vector<std::filesystem::path> files{options.database};
  files.insert(files.end(), options.more_databases.begin(), options.more_databases.end());
  return files;
}

IndexSummary index_database(const std::filesystem::path& database, const std::vector<std::filesystem::path>& inputs,
                            const IndexOptions& options, bool rebuild, const ProgressFn& progress) {
  const std::vector<std::filesystem::path> files = collect_model_files(inputs);
  Database db = Database::open_for_writing(database, database_params(options), rebuild);
  return index_files(db, files, options, progress);
}

DatabaseSearch search_database(const std::string& query, const DatabaseSearchOptions& options) {
  return run_search(options, [&](const DatabaseSet& db, DatabaseSearch& out, const MrgFetch& fetch) {
    return resolve_query(query, out.entries, options.descriptor, db.params(), &out.query_label, fetch);
  });
}

DatabaseSearch search_database(const Mrg& query, const DatabaseSearchOptions& options) {
  return run_search(options, [&](const DatabaseSet& db, DatabaseSearch& out, const MrgFetch&) {
    out.query_label = "MRG";
    return query_from_mrg(query, options.descriptor, db.params(), out.query_label);
  });
}

DatabaseSearch search_database(const TriMesh& query, const DatabaseSearchOptions& options) {
  return run_search(options, [&](const DatabaseSet& db, DatabaseSearch& out, const MrgFetch&) {
    out.query_label = "mesh";
    return query_from_mesh(query, options.descriptor, db.params(), out.query_label);
  });
}

std::vector<Entry> entries_with_unique_names(const DatabaseSet& dbs, Descriptor descriptor) {
  std::vector<Entry> entries = dbs.load_entries(descriptor);
  std::map<std::string, const Entry*> seen;
  for (const Entry& e : entries) {
    auto [it, inserted] = seen.emplace(e.name, &e);
    if (!inserted)
      throw InputError(
          fmt::format("{}: model name '{}' is used by two files ({} and {}); matrix rows need unique names",
                      dbs.label(), e.name, it->second->path, e.path));
  }
  if (entries.empty())
    throw InputError(fmt::format("{}: no model with a {} descriptor", dbs.label(), descriptor_name(descriptor)));
  return entries;
}

SimilarityMatrix database_matrix(const std::filesystem::path& database, Descriptor descriptor,
                                 const MatchOptions& options, const ProgressFn& progress,
                                 const std::vector<std::filesystem::path>& more_databases) {
  std::vector<std::filesystem::path> files{database};
  files.insert(files.end(), more_databases.begin(), more_databases.end());
  const DatabaseSet dbs = DatabaseSet::open(files);
  const std::vector<Entry> entries = entries_with_unique_names(dbs, descriptor);
  return similarity_matrix(entries, descriptor, options, progress);
}

Evaluation evaluate_retrieval(const EvaluationOptions& options, const ProgressFn& progress) {
  if (options.database.empty() == options.matrix.empty())
    throw InputError("evaluation needs one of a database or a matrix");
  const Classification cla = read_cla(options.classes);
  const IdMap ids = options.ids.empty() ? IdMap{} : read_id_map(options.ids);
  SimilarityMatrix m = options.matrix.empty() ? database_matrix(options.database, options.descriptor, options.match,
                                                                progress, options.more_databases)
                                              : read_matrix(options.matrix, options.matrix_format, &cla);
  m = with_benchmark_names(std::move(m), cla, options.ids.empty() ? nullptr : &ids);
  return {evaluate(m, cla, options.eval), m.size()};
}

MatrixFile write_matrix_file(const SimilarityMatrix& matrix, const std::filesystem::path& path,
                             const MatrixFileOptions& options) {
  MatrixFile file;
  file.format = options.format.value_or(matrix_format_of_name(path));
  if (options.classes.empty()) {
    if (file.format != MatrixFormat::tsv)
      throw InputError(
          fmt::format("{}: a {} matrix has no names; its rows follow a classification: give --classes "
                      "FILE.cla",
                      path.string(), matrix_format_name(file.format)));
    write_matrix(matrix, path, file.format);
    file.models = matrix.size();
    return file;
  }
  const Classification cla = read_cla(options.classes);
  const IdMap ids = options.ids.empty() ? IdMap{} : read_id_map(options.ids);
  const SimilarityMatrix ordered =
      in_benchmark_order(matrix, cla, options.ids.empty() ? nullptr : &ids, &file.left_out);
  write_matrix(ordered, path, file.format);
  file.models = ordered.size();
  return file;
}

void write_pr_tsv(const EvalResult& r, const std::filesystem::path& path) {
  std::string out = "recall\tprecision\n";
  for (std::size_t i = 0; i < r.pr_recall.size(); ++i)
    out += fmt::format("{}\t{}\n", r.pr_recall[i], r.pr_precision[i]);
  write_file_safely(path, out, /*allow_stdout=*/true);
}

}  // namespace topomatch::api
