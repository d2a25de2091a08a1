// Pictures (docs/rendering.md): each kind of `topomatch render` as one call.

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <climits>
#include <cstdint>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

#include "api/api.h"
#include "common/error.h"
#include "db/index.h"
#include "db/preset.h"
#include "db/query.h"
#include "mesh/io.h"
#include "reeb/mrg_io.h"

namespace topomatch::api {
namespace {

namespace fs = std::filesystem;

void require_file(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(fmt::format("{}: no such file", path.string()));
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// The configuration an eval --json output records (made_with): its preset's
// name, with " + flags" when its matching options are not the preset's own.
std::string recorded_preset(const nlohmann::json& j) {
  if (!j.contains("made_with") || !j["made_with"].is_object()) return "";
  const nlohmann::json& made = j["made_with"];
  if (!made.contains("preset") || !made["preset"].is_string()) return "";
  const std::string name = made["preset"].get<std::string>();
  const std::vector<std::string> known = preset_names();
  if (std::find(known.begin(), known.end(), name) == known.end()) return name;
  const nlohmann::json own = nlohmann::json::parse(match_options_to_json(preset_configuration(name).match).dump());
  const bool same = !made.contains("match") || made["match"] == own;
  return same ? name : name + " + flags";
}

// The "pr" field of `topomatch eval --json` output, in either of its two forms.
void read_pr_json(const std::string& text, const std::string& path, PrCurve& curve) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("{}: not valid JSON: {}", path, e.what()));
  }
  if (!j.contains("pr"))
    throw InputError(fmt::format("{}: no \"pr\" field (write it with topomatch eval --json)", path));
  const nlohmann::json& pr = j["pr"];
  auto number = [&](const nlohmann::json& v, const char* what) {
    if (!v.is_number()) throw InputError(fmt::format("{}: a {} in \"pr\" is not a number", path, what));
    return v.get<double>();
  };
  if (pr.is_object() && pr.contains("recall") && pr.contains("precision") && pr["recall"].is_array() &&
      pr["precision"].is_array()) {
    if (pr["recall"].size() != pr["precision"].size()) {
      throw InputError(fmt::format("{}: \"pr\" has {} recall and {} precision values", path, pr["recall"].size(),
                                   pr["precision"].size()));
    }
    for (std::size_t i = 0; i < pr["recall"].size(); ++i) {
      curve.points.emplace_back(number(pr["recall"][i], "recall"), number(pr["precision"][i], "precision"));
    }
  } else if (pr.is_array()) {
    for (const auto& p : pr) {
      if (!p.is_object() || !p.contains("recall") || !p.contains("precision")) {
        throw InputError(fmt::format("{}: \"pr\" entries need recall and precision", path));
      }
      curve.points.emplace_back(number(p["recall"], "recall"), number(p["precision"], "precision"));
    }
  } else {
    throw InputError(fmt::format("{}: \"pr\" is neither {{recall: [...], precision: [...]}} nor a list", path));
  }
  std::vector<std::string> made_with;
  if (j.contains("descriptor") && j["descriptor"].is_string()) made_with.push_back(j["descriptor"].get<std::string>());
  if (const std::string preset = recorded_preset(j); !preset.empty()) made_with.push_back(preset);
  if (!made_with.empty()) curve.label += " (" + fmt::format("{}", fmt::join(made_with, ", ")) + ")";
}

// "recall<TAB>precision" rows of `topomatch eval --pr-out`, under an optional header.
void read_pr_tsv(const std::string& text, const std::string& path, PrCurve& curve) {
  std::istringstream lines(text);
  std::string line;
  std::size_t number = 0;
  while (std::getline(lines, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line.rfind("recall", 0) == 0) continue;
    std::istringstream fields(line);
    double r = 0, p = 0;
    std::string rest;
    if (!(fields >> r >> p) || (fields >> rest)) {
      throw InputError(fmt::format("{}:{}: expected \"recall<TAB>precision\"", path, number));
    }
    curve.points.emplace_back(r, p);
  }
}

Image draw_sheet(const std::string& query_path, const std::string& query_caption,
                 const std::vector<std::pair<std::string, std::string>>& shown, SheetOptions s) {
  s.thumbnail_size = largest_thumbnail(shown.size(), s);
  const SheetEntry query{load_mesh(query_path), query_caption};
  std::vector<SheetEntry> results;
  for (const auto& [path, caption] : shown) results.push_back({load_mesh(path), caption});
  return render_sheet(query, results, s);
}

}  // namespace

Image picture_mu(const fs::path& mesh_file, std::uint32_t contours, const RenderOptions& view,
                 const PipelineOptions& pipeline, ScalarPictureOptions picture) {
  const PipelineResult r = build_mrg_from_file(mesh_file, pipeline);
  if (pipeline.scalar_function == ScalarFunction::mu) {
    picture.title = "mu_n";
    picture.normalisation = "mu_n = (mu - min mu) / max mu, paper 4.1";
  } else {
    picture.title = "height_n";
    picture.normalisation.clear();
  }
  return render_scalar_picture(r.mesh, r.mrg.vertex_mu_n, contours, view, picture);
}

Image picture_mrg(const fs::path& mesh_file, std::uint32_t level, const RenderOptions& view,
                  const PipelineOptions& pipeline) {
  if (level >= pipeline.rnum) {
    throw InputError(fmt::format("render mrg: level {} does not exist (levels are 0 to {} with --rnum {})", level,
                                 pipeline.rnum - 1, pipeline.rnum));
  }
  const PipelineResult r = build_mrg_from_file(mesh_file, pipeline);
  return render_graph(r.mesh, graph_view(r.mrg, r.mesh, level), view);
}

std::vector<std::int32_t> part_ids(std::size_t triangles, const std::vector<PartPair>& pairs, bool r_side) {
  std::vector<std::int32_t> ids(triangles, -1);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    for (std::uint32_t t : r_side ? pairs[k].r_triangles : pairs[k].s_triangles) {
      if (t < triangles && ids[t] < 0) ids[t] = static_cast<std::int32_t>(k);
    }
  }
  return ids;
}

Image picture_parts(const fs::path& a, const fs::path& b, const RenderOptions& view, const PipelineOptions& pipeline,
                    const MatchOptions& match_options) {
  const PartComparison c = compare_parts(a, b, pipeline, match_options);
  const PipelineResult& ra = c.a;
  const PipelineResult& rb = c.b;
  const std::vector<PartPair>& pairs = c.parts;
  const std::string caption_b =
      fmt::format("{}\nSIM {:.3f}, {} matched parts", model_name(b), c.match.similarity, pairs.size());
  return render_correspondence(ra.mesh, part_ids(ra.mesh.triangle_count(), pairs, true), rb.mesh,
                               part_ids(rb.mesh.triangle_count(), pairs, false), view, model_name(a) + "\n ",
                               caption_b);
}

std::vector<std::pair<std::string, double>> read_result_list(const fs::path& path, std::size_t k) {
  require_file(path);
  std::ifstream in(path);
  std::vector<std::pair<std::string, double>> rows;
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line) && rows.size() < k) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const auto tab = line.find('\t');
    if (tab == std::string::npos) {
      throw InputError(fmt::format("{}:{}: expected \"mesh path<TAB>similarity\"", path.string(), number));
    }
    double sim = 0;
    try {
      std::size_t used = 0;
      sim = std::stod(line.substr(tab + 1), &used);
      if (used != line.size() - tab - 1) throw std::invalid_argument("trailing text");
    } catch (const std::exception&) {
      throw InputError(fmt::format("{}:{}: the similarity is not a number", path.string(), number));
    }
    rows.emplace_back(line.substr(0, tab), sim);
  }
  return rows;
}

int largest_thumbnail(std::size_t results, SheetOptions options) {
  int lo = 16, hi = 2048;
  auto fits = [&](int thumb) {
    options.thumbnail_size = thumb;
    const auto [w, h] = sheet_size(results, options);
    return w <= options.view.width && h <= options.view.height;
  };
  if (!fits(lo)) {
    throw InputError(fmt::format("render sheet: {} x {} pixels cannot hold {} results", options.view.width,
                                 options.view.height, results));
  }
  while (lo < hi) {
    const int mid = (lo + hi + 1) / 2;
    if (fits(mid)) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

Image picture_sheet(const SheetPictureOptions& options) {
  const std::string& text = options.query;
  if (options.database.empty() == options.list.empty()) throw InputError("render sheet: give one of --db or --list");
  SheetOptions s = options.sheet;
  // (path, caption) of the query and of each result, in rank order.
  std::string query_path = text;
  const std::string query_caption = model_name(text);
  std::vector<std::pair<std::string, std::string>> shown;
  if (!options.database.empty()) {
    Database db = Database::open(options.database);
    std::vector<Entry> entries = db.load_entries(options.descriptor);
    const Query query = resolve_query(text, entries, options.descriptor, db.params());
    if (const QueryText parsed = parse_query_text(text); !parsed.file) {
      const auto it =
          std::find_if(entries.begin(), entries.end(), [&](const Entry& e) { return e.name == parsed.text; });
      if (it == entries.end()) throw InputError(fmt::format("render sheet: {}: no such file or model", text));
      query_path = it->path;
    } else if (is_mrg_file(text)) {
      throw InputError(fmt::format("render sheet: {}: an MRG file has no mesh to draw; give the mesh", text));
    }
    SearchOptions so;
    so.k = options.k;
    so.match = options.match;
    const SearchResult r = search(query, entries, options.descriptor, so);
    for (std::size_t i = 0; i < r.hits.size(); ++i) {
      const Entry& e = entries[r.hits[i].entry];
      shown.emplace_back(e.path, fmt::format("#{} {}\n{:.4f}", i + 1, e.name, r.hits[i].similarity));
    }
    s.title = fmt::format("query: {} ({}, {})", query_caption, descriptor_name(options.descriptor),
                          model_name(options.database));
  } else {
    for (const auto& [path, sim] : read_result_list(options.list, options.k))
      shown.emplace_back(path, fmt::format("#{} {}\n{:.4f}", shown.size() + 1, model_name(path), sim));
    s.title = fmt::format("query: {}", query_caption);
  }
  return draw_sheet(query_path, query_caption, shown, s);
}

ClassOrderedMatrix order_by_class(const SimilarityMatrix& m, const Classification* cla) {
  const std::size_t n = m.size();
  std::vector<std::size_t> order(n);
  std::vector<std::string> class_of(n);
  std::vector<std::pair<std::size_t, std::size_t>> rank(n, {SIZE_MAX, 0});
  if (cla) {
    std::map<std::string, std::pair<std::size_t, std::size_t>> where;
    for (std::size_t c = 0; c < cla->classes.size(); ++c) {
      for (std::size_t i = 0; i < cla->classes[c].models.size(); ++i) where[cla->classes[c].models[i]] = {c, i};
    }
    for (std::size_t i = 0; i < n; ++i) {
      const auto it = where.find(m.names[i]);
      if (it != where.end()) {
        rank[i] = it->second;
        class_of[i] = cla->classes[it->second.first].name;
      } else {
        class_of[i] = "(unclassified)";
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    return std::tie(rank[x], m.names[x]) < std::tie(rank[y], m.names[y]);
  });
  ClassOrderedMatrix out;
  out.values.assign(n, std::vector<double>(n));
  out.names.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    out.names[i] = m.names[order[i]];
    if (cla) out.classes.push_back(class_of[order[i]]);
    for (std::size_t j = 0; j < n; ++j) out.values[i][j] = m.at(order[i], order[j]);
  }
  return out;
}

Image picture_matrix(const MatrixPictureOptions& options) {
  if (options.database.empty() == options.matrix.empty())
    throw InputError("render matrix: give one of --db or --matrix");
  SimilarityMatrix m;
  std::optional<Classification> cla;
  if (!options.classes.empty()) {
    require_file(options.classes);
    cla = read_cla(options.classes);
  }
  if (!options.matrix.empty()) {
    require_file(options.matrix);
    m = read_matrix(options.matrix, std::nullopt, cla ? &*cla : nullptr);
  } else {
    m = database_matrix(options.database, options.descriptor, options.match);
  }
  const ClassOrderedMatrix ordered = order_by_class(m, cla ? &*cla : nullptr);
  return render_matrix(ordered.values, ordered.names, ordered.classes, options.picture);
}

PrCurve read_pr_curve(const fs::path& path) {
  require_file(path);
  const std::string text = read_text(path);
  PrCurve curve;
  curve.label = model_name(path);
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && text[first] == '{') read_pr_json(text, path.string(), curve);
  else read_pr_tsv(text, path.string(), curve);
  if (curve.points.empty()) throw InputError(fmt::format("{}: no precision-recall points", path.string()));
  return curve;
}

Image picture_pr(const std::vector<std::string>& inputs, const std::vector<std::string>& labels,
                 const PrOptions& options) {
  if (!labels.empty() && labels.size() != inputs.size()) {
    throw InputError(fmt::format("render pr: {} labels for {} inputs", labels.size(), inputs.size()));
  }
  std::vector<PrCurve> curves;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    curves.push_back(read_pr_curve(inputs[i]));
    if (!labels.empty()) curves.back().label = labels[i];
  }
  return render_pr(curves, options);
}

}  // namespace topomatch::api
