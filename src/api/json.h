#pragma once
// JSON forms of the API's results, as `topomatch ... --json` prints them and
// as an HTTP service would send them. Field names are part of the interface
// (docs/database.md, docs/retrieval.md).

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "api/api.h"
#include "db/preset.h"

namespace topomatch::api {

nlohmann::json to_json(const StageTimes& times);  ///< {"stage": ms, ...} in stage order
nlohmann::json to_json(const MeshStats& stats);
nlohmann::json to_json(const MrgParams& params);  ///< reeb/mrg_io.h's mrg_params_to_json
nlohmann::json to_json(const RetrievalStats& stats);

/// What made a result, carried by every `--json` output under "made_with":
/// {"version", "preset", "mrg": MRG parameters, "match": matching options}
/// (db/preset.h's configuration_to_json, with the program version).
nlohmann::json provenance_json(const Configuration& configuration);

/// The names configuration_from_json accepts: "preset", the JSON keys of
/// reeb/params.h's for_each_param, "max_resampled_vertices" and the keys of
/// match_options_to_json (db/preset.h), in that order.
std::vector<std::string> setting_names();

/// The configuration of settings keyed by those names: the preset named by
/// "preset" (default: the front ends' default, db/preset.h) with each other
/// given key overriding its value, as the CLI's flags override --preset.
/// Booleans must be JSON booleans, integers integers, numbers finite and
/// inside the ranges of reeb/params.h (w, bin_weight [0, 1];
/// max_exhaustive_set [2, 16]); label_rule a rule name. null gives the
/// default preset. Throws InputError "<what>: <reason>" for an unknown key
/// (listing the known ones), a wrong type or a value out of range.
Configuration configuration_from_json(const nlohmann::json& settings, const std::string& what = "options");

/// The inverse of configuration_from_json: the settings (preset, every
/// pipeline parameter, max_resampled_vertices, every matching option) that
/// give `configuration` back, e.g. to hand a command line's options to the
/// Python module.
nlohmann::json settings_json(const Configuration& configuration);

/// `info --json`: the mesh statistics, "input", "params", "nodes",
/// "cross_level_edges", "levels" (nodes, edges, components, cycle_rank) and "time_ms".
nlohmann::json info_json(const std::string& input, const ModelInfo& info);

/// `compare --json`: "a", "b", "similarity", "matches", "boundary_set_matches",
/// and with `pairs` the matched R-node pairs (level, a, b, sim).
nlohmann::json compare_json(const std::string& a, const std::string& b, const MatchResult& result, bool pairs);

/// `compare --truth --json`'s "truth": "vertices", "area_share" and per level
/// "level", "accuracy", "matched", "random_same_range", "keeps_range".
nlohmann::json truth_json(const CorrespondenceAccuracy& accuracy);

/// `compare --json` of three or more models: "inputs" (as given), "names"
/// and "similarity", one row of similarities per model.
nlohmann::json matrix_json(const std::vector<std::string>& inputs, const SimilarityMatrix& matrix);

/// `db list --json`: per model "name", "path", "ok", "error", "vertices", "rnodes".
nlohmann::json models_json(const std::vector<ModelRecord>& rows);

/// `search --json`: the query, the database (its file; an array of the
/// files for shards searched as one), the descriptor, k, counts, times and
/// the ranked results (rank, name, similarity, path; and "database", the
/// file holding it, when several were searched).
nlohmann::json search_json(const std::string& query, const DatabaseSearchOptions& options,
                           const DatabaseSearch& search);

/// The same fields as search_json for a search over a resident database
/// (time_ms.load is 0: nothing was read for it).
nlohmann::json search_json(const std::string& query, const SearchOptions& options, const ResidentSearch& search);

/// compare_json of a part comparison plus, for each side ("a_mesh", "b_mesh"),
/// the mesh the parts refer to: "positions" (3 floats per vertex),
/// "triangles" (3 indices per triangle) and "part_ids" (one per triangle:
/// the index of its corresponding pair, -1 if none; api.h's part_ids), and
/// "parts", the number of corresponding pairs.
nlohmann::json parts_json(const std::string& a, const std::string& b, const PartComparison& comparison);

/// A mesh for display: {"positions": [x, y, z, ...], "triangles": [i, j, k, ...]}
/// with coordinates rounded to float.
nlohmann::json mesh_json(const TriMesh& mesh);

/// A page of the models of a resident database, in entry order:
/// {"models": total, "offset", "limit", "items": [{"name", "path", "rnodes",
/// "size", "build_ms", and the MeshStats fields}]}. `selected`, when not
/// empty, holds one flag per entry: only flagged entries are listed and
/// counted (a class filter).
nlohmann::json models_json(const ResidentDatabase& db, std::size_t offset, std::size_t limit,
                           const std::vector<bool>& selected = {});

/// `db merge --json`: "shards", "rows", "written", "unchanged", "older",
/// "conflicts" ([{"path", "kept": {"database", "hash", "indexed_at"},
/// "others": [...]}]) and "damaged" ([{"database", "path"}]).
nlohmann::json merge_json(const MergeSummary& summary);

/// `eval --json`: the overall statistics, "source", "descriptor" (with a
/// database), "classes", counts, "per_class" and "pr".
nlohmann::json eval_json(const EvaluationOptions& options, const Evaluation& evaluation);

}  // namespace topomatch::api
