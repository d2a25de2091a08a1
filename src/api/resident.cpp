// A database held in memory by a long-running front end: reading it once,
// searching a snapshot, the models' meshes, thumbnails and part comparisons.

#include <fmt/format.h>

#include <chrono>
#include <map>
#include <system_error>

#include "api/api.h"

#include "common/error.h"
#include "db/query.h"
#include "mesh/io.h"
#include "render/image.h"

namespace topomatch::api {
namespace {

void stat_file(const std::filesystem::path& path, std::int64_t& mtime_ns, std::int64_t& size) {
  std::error_code ec;
  const auto time = std::filesystem::last_write_time(path, ec);
  mtime_ns = ec ? 0 : std::chrono::duration_cast<std::chrono::nanoseconds>(time.time_since_epoch()).count();
  const auto bytes = std::filesystem::file_size(path, ec);
  size = ec ? 0 : static_cast<std::int64_t>(bytes);
}

PipelineOptions parts_pipeline(const MrgParams& params) {
  PipelineOptions options;
  try {
    options = pipeline_options_for(params);
  } catch (const InputError& e) {
    throw DatabaseError(std::string("the database's ") + e.what());
  }
  options.keep_parts = true;
  return options;
}

PipelineResult build_side(const CompareSide& side, const PipelineOptions& options) {
  if ((side.entry == nullptr) == (side.mesh == nullptr))
    throw InputError(fmt::format("{}: a compared side is either a model or a mesh", side.label));
  if (side.entry) return build_mrg_from_mesh(model_mesh(*side.entry), options);
  try {
    return build_mrg_from_mesh(*side.mesh, options);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", side.label, e.what()));
  }
}

}  // namespace

DatabaseVersion database_version(const std::filesystem::path& path) {
  DatabaseVersion v;
  stat_file(path, v.db_mtime_ns, v.db_size);
  stat_file(path.string() + "-wal", v.wal_mtime_ns, v.wal_size);
  return v;
}

std::string ResidentDatabase::label() const {
  std::string out;
  for (const std::filesystem::path& p : paths) out += (out.empty() ? "" : " + ") + p.string();
  return out;
}

bool ResidentDatabase::changed() const {
  for (std::size_t i = 0; i < paths.size(); ++i)
    if (database_version(paths[i]) != versions[i]) return true;
  return false;
}

std::shared_ptr<const ResidentDatabase> open_resident_database(const std::filesystem::path& path,
                                                               Descriptor descriptor) {
  return open_resident_database(std::span(&path, 1), descriptor);
}

std::shared_ptr<const ResidentDatabase> open_resident_database(std::span<const std::filesystem::path> paths,
                                                               Descriptor descriptor) {
  Stopwatch watch;
  auto out = std::make_shared<ResidentDatabase>();
  std::map<std::string, ModelSummary> by_path;
  {
    // The b-trees a search reads whole are checked at open; the MRGs carry
    // their CRC32 and SQLite reports any damaged page the rest of the read
    // meets, so the whole-file check (seconds at 100,000 models) is not repeated here.
    const DatabaseSet dbs = DatabaseSet::open(paths, OpenCheck::search_index);
    out->paths.assign(paths.begin(), paths.end());
    out->params = dbs.params();
    out->descriptor = descriptor;
    out->entries = dbs.load_entries(descriptor, &out->models_without_descriptor, true, &out->shard_of);
    for (std::size_t i = 0; i < dbs.size(); ++i)
      for (const ModelRecord& r : dbs.database(i).records(/*with_blobs=*/false))
        by_path[r.path] = {r.stats, r.rnodes, r.size, r.build_ms};
  }
  // After closing: opening and closing may touch the write-ahead log (SQLite
  // checkpoints it), which is no change of content.
  for (const std::filesystem::path& p : paths) out->versions.push_back(database_version(p));
  out->models.reserve(out->entries.size());
  for (const Entry& e : out->entries) {
    auto it = by_path.find(e.path);  // absent only if a row changed between the two reads
    out->models.push_back(it == by_path.end() ? ModelSummary{} : it->second);
  }
  out->load_ms = watch.lap();
  return out;
}

const Entry* find_resident_model(const ResidentDatabase& db, const std::string& name) {
  return find_model(name, db.entries);
}

ResidentSearch search_resident(std::shared_ptr<const ResidentDatabase> db, const std::string& name,
                               const SearchOptions& options) {
  Stopwatch watch;
  ResidentSearch out;
  const Entry* entry = find_model(name, db->entries);
  if (!entry) throw InputError(fmt::format("{}: no model of this name in {}", name, db->label()));
  const Query query = query_of_entry(*entry);
  out.query_label = fmt::format("{} ({})", name, entry->path);
  out.query_ms = watch.lap();
  out.result = search(query, db->entries, db->descriptor, options);
  out.search_ms = watch.lap();
  out.db = std::move(db);
  return out;
}

ResidentSearch search_resident(std::shared_ptr<const ResidentDatabase> db, const TriMesh& mesh,
                               const std::string& label, const SearchOptions& options) {
  Stopwatch watch;
  ResidentSearch out;
  const Query query = query_from_mesh(mesh, db->descriptor, db->params, label);
  out.query_label = label;
  out.query_ms = watch.lap();
  out.result = search(query, db->entries, db->descriptor, options);
  out.search_ms = watch.lap();
  out.db = std::move(db);
  return out;
}

TriMesh model_mesh(const Entry& entry) { return load_mesh(entry.path); }

std::vector<std::byte> model_thumbnail(const Entry& entry, int size) {
  RenderOptions view;
  view.width = size;
  view.height = size;
  view.principal_axes = true;
  view.supersample = 2;
  return encode_png(render_plain(model_mesh(entry), view), entry.path.c_str());
}

PartComparison compare_resident(const ResidentDatabase& db, const CompareSide& a, const CompareSide& b,
                                const MatchOptions& options) {
  const PipelineOptions pipeline = parts_pipeline(db.params.mrg);
  PartComparison out;
  out.a = build_side(a, pipeline);
  out.b = build_side(b, pipeline);
  out.match = match(out.a.mrg, out.b.mrg, options);
  out.parts = correspond_parts(out.a.mrg, out.b.mrg, out.match);
  return out;
}

}  // namespace topomatch::api
