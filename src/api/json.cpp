#include "api/json.h"

#include "common/version.h"

#include "reeb/mrg_io.h"

namespace topomatch::api {
namespace {

nlohmann::json ids_json(const std::vector<NodeId>& ids) {
  nlohmann::json list = nlohmann::json::array();
  for (NodeId id : ids) list.push_back(id.value);
  return list;
}

}  // namespace

nlohmann::json to_json(const StageTimes& times) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [name, ms] : times.stages) j[name] = ms;
  return j;
}

nlohmann::json to_json(const MeshStats& s) {
  nlohmann::json j = nlohmann::json::object();
  for_each_field(s, [&](const char* name, const auto& value) { j[name] = value; });
  return j;
}

nlohmann::json to_json(const MrgParams& p) { return nlohmann::json(mrg_params_to_json(p)); }

nlohmann::json provenance_json(const Configuration& configuration) {
  nlohmann::json out = {{"version", version_string()}};
  const nlohmann::ordered_json c = configuration_to_json(configuration);  // items() refers to it
  for (const auto& [key, value] : c.items()) out[key] = value;
  return out;
}

nlohmann::json to_json(const RetrievalStats& s) {
  return {{"queries", s.queries}, {"nn", s.nn}, {"ft", s.ft}, {"st", s.st}, {"e", s.e}, {"dcg", s.dcg}, {"map", s.map}};
}

nlohmann::json models_json(const std::vector<ModelRecord>& rows) {
  nlohmann::json out = nlohmann::json::array();
  for (const ModelRecord& r : rows)
    out.push_back({{"name", r.name},
                   {"path", r.path},
                   {"ok", r.ok},
                   {"error", r.error},
                   {"vertices", r.stats.vertices},
                   {"rnodes", r.rnodes}});
  return out;
}

nlohmann::json matrix_json(const std::vector<std::string>& inputs, const SimilarityMatrix& matrix) {
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t i = 0; i < matrix.size(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (std::size_t j = 0; j < matrix.size(); ++j) row.push_back(matrix.at(i, j));
    rows.push_back(std::move(row));
  }
  return {{"inputs", inputs}, {"names", matrix.names}, {"similarity", std::move(rows)}};
}

nlohmann::json info_json(const std::string& input, const ModelInfo& info) {
  const Mrg& mrg = info.mrg;
  nlohmann::json out = to_json(mrg.stats);
  out["input"] = input;
  out["params"] = to_json(mrg.params);
  out["nodes"] = mrg.node_count();
  out["cross_level_edges"] = mrg.cross_edges.size();
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t l = 0; l < info.levels.size(); ++l) {
    const LevelSummary& s = info.levels[l];
    list.push_back({{"level", l},
                    {"nodes", s.nodes},
                    {"edges", s.edges},
                    {"components", s.components},
                    {"cycle_rank", s.cycle_rank()}});
  }
  out["levels"] = std::move(list);
  out["time_ms"] = to_json(info.times);
  return out;
}

nlohmann::json compare_json(const std::string& a, const std::string& b, const MatchResult& result, bool pairs) {
  nlohmann::json out = {{"a", a},
                        {"b", b},
                        {"similarity", result.similarity},
                        {"matches", result.stats.matches},
                        {"boundary_set_matches", result.stats.set_matches}};
  if (pairs) {
    nlohmann::json list = nlohmann::json::array();
    for (const MatchedPair& p : result.pairs)
      list.push_back({{"level", p.level}, {"a", ids_json(p.r_nodes)}, {"b", ids_json(p.s_nodes)}, {"sim", p.sim}});
    out["pairs"] = std::move(list);
  }
  return out;
}

nlohmann::json truth_json(const CorrespondenceAccuracy& accuracy) {
  nlohmann::json levels = nlohmann::json::array();
  for (std::size_t l = 0; l < accuracy.levels.size(); ++l) {
    const LevelAccuracy& x = accuracy.levels[l];
    levels.push_back({{"level", l},
                      {"accuracy", x.accuracy},
                      {"matched", x.matched},
                      {"random_same_range", x.random},
                      {"keeps_range", x.keeps_range}});
  }
  return {{"vertices", accuracy.vertices}, {"area_share", accuracy.area_share}, {"levels", std::move(levels)}};
}

namespace {

/// What a search JSON says, from wherever the entries came.
struct SearchView {
  std::vector<std::string> databases;
  std::span<const std::uint32_t> shard_of;  ///< entries.size(): index into databases
  Descriptor descriptor;
  std::size_t k;
  std::span<const Entry> entries;
  std::size_t models_without_descriptor;
  const SearchResult& result;
  double load_ms, query_ms, search_ms;
};

nlohmann::json search_view_json(const std::string& query, const SearchView& s) {
  nlohmann::json results = nlohmann::json::array();
  for (std::size_t i = 0; i < s.result.hits.size(); ++i) {
    const Entry& e = s.entries[s.result.hits[i].entry];
    results.push_back(
        {{"rank", i + 1}, {"name", e.name}, {"similarity", s.result.hits[i].similarity}, {"path", e.path}});
    // Shards searched as one: which file holds each result.
    if (s.databases.size() > 1) results.back()["database"] = s.databases[s.shard_of[s.result.hits[i].entry]];
  }
  return {{"query", query},
          {"database", s.databases.size() == 1 ? nlohmann::json(s.databases.front()) : nlohmann::json(s.databases)},
          {"descriptor", descriptor_name(s.descriptor)},
          {"k", s.k},
          {"models", s.entries.size()},
          {"models_without_descriptor", s.models_without_descriptor},
          {"comparisons", s.result.comparisons},
          {"saved", s.result.saved},
          {"stopped", s.result.stopped},
          {"exact", s.result.exact},
          {"time_ms", {{"load", s.load_ms}, {"query", s.query_ms}, {"search", s.search_ms}}},
          {"results", std::move(results)}};
}

nlohmann::json side_json(const TriMesh& mesh, const std::vector<PartPair>& parts, bool r_side) {
  nlohmann::json out = mesh_json(mesh);
  out["part_ids"] = part_ids(mesh.triangle_count(), parts, r_side);
  return out;
}

}  // namespace

nlohmann::json search_json(const std::string& query, const DatabaseSearchOptions& options, const DatabaseSearch& s) {
  return search_view_json(query, {s.databases, s.shard_of, options.descriptor, options.search.k, s.entries,
                                  s.models_without_descriptor, s.result, s.load_ms, s.query_ms, s.search_ms});
}

nlohmann::json search_json(const std::string& query, const SearchOptions& options, const ResidentSearch& s) {
  std::vector<std::string> files;
  for (const std::filesystem::path& p : s.db->paths) files.push_back(p.string());
  return search_view_json(query, {files, s.db->shard_of, s.db->descriptor, options.k, s.db->entries,
                                  s.db->models_without_descriptor, s.result, 0.0, s.query_ms, s.search_ms});
}

namespace {

nlohmann::json version_json(const RowVersion& v) {
  return {{"database", v.database}, {"hash", v.hash}, {"indexed_at", v.indexed_at}};
}

}  // namespace

nlohmann::json merge_json(const MergeSummary& m) {
  nlohmann::json conflicts = nlohmann::json::array();
  for (const MergeConflict& c : m.conflicts) {
    nlohmann::json others = nlohmann::json::array();
    for (const RowVersion& v : c.others) others.push_back(version_json(v));
    conflicts.push_back({{"path", c.path}, {"kept", version_json(c.kept)}, {"others", std::move(others)}});
  }
  nlohmann::json damaged = nlohmann::json::array();
  for (const DamagedRow& d : m.damaged) damaged.push_back({{"database", d.database}, {"path", d.path}});
  return {{"shards", m.shards},           {"rows", m.rows},   {"written", m.written},
          {"unchanged", m.unchanged},     {"older", m.older}, {"conflicts", std::move(conflicts)},
          {"damaged", std::move(damaged)}};
}

nlohmann::json parts_json(const std::string& a, const std::string& b, const PartComparison& c) {
  nlohmann::json out = compare_json(a, b, c.match, /*pairs=*/false);
  out["parts"] = c.parts.size();
  out["a_mesh"] = side_json(c.a.mesh, c.parts, /*r_side=*/true);
  out["b_mesh"] = side_json(c.b.mesh, c.parts, /*r_side=*/false);
  return out;
}

nlohmann::json mesh_json(const TriMesh& mesh) {
  std::vector<float> xyz;
  xyz.reserve(mesh.vertex_count() * 3);
  for (const Vec3& p : mesh.positions)
    for (double c : p) xyz.push_back(static_cast<float>(c));
  std::vector<std::uint32_t> indices;
  indices.reserve(mesh.triangle_count() * 3);
  for (const Triangle& t : mesh.triangles) indices.insert(indices.end(), t.begin(), t.end());
  return {{"positions", std::move(xyz)}, {"triangles", std::move(indices)}};
}

nlohmann::json models_json(const ResidentDatabase& db, std::size_t offset, std::size_t limit,
                           const std::vector<bool>& selected) {
  nlohmann::json items = nlohmann::json::array();
  std::size_t total = 0;
  for (std::size_t i = 0; i < db.entries.size(); ++i) {
    if (!selected.empty() && !selected[i]) continue;
    if (total >= offset && total - offset < limit) {
      const ModelSummary& m = db.models[i];
      nlohmann::json item = {{"name", db.entries[i].name},
                             {"path", db.entries[i].path},
                             {"rnodes", m.rnodes},
                             {"size", m.size},
                             {"build_ms", m.build_ms}};
      const nlohmann::json stats = to_json(m.stats);  // items() refers to it
      for (const auto& [key, value] : stats.items()) item[key] = value;
      items.push_back(std::move(item));
    }
    ++total;
  }
  return {{"models", total}, {"offset", offset}, {"limit", limit}, {"items", std::move(items)}};
}

nlohmann::json eval_json(const EvaluationOptions& options, const Evaluation& evaluation) {
  const EvalResult& r = evaluation.result;
  nlohmann::json out = to_json(r.overall);
  const bool from_matrix = !options.matrix.empty();
  out["source"] = from_matrix ? options.matrix.string() : options.database.string();
  if (!from_matrix) out["descriptor"] = descriptor_name(options.descriptor);
  out["classes"] = options.classes.string();
  out["models"] = evaluation.models;
  out["ignored_models"] = r.ignored_models;
  out["singleton_queries"] = r.singleton_queries;
  nlohmann::json per_class = nlohmann::json::array();
  for (std::size_t c = 0; c < r.class_names.size(); ++c) {
    nlohmann::json j = to_json(r.per_class[c]);
    j["class"] = r.class_names[c];
    per_class.push_back(std::move(j));
  }
  out["per_class"] = std::move(per_class);
  out["pr"] = {{"recall", r.pr_recall}, {"precision", r.pr_precision}};
  return out;
}

}  // namespace topomatch::api
