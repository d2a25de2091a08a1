// topomatch render KIND ...: pictures of mu_n, MRGs, part correspondences,
// search sheets, similarity matrices and precision-recall curves
// (docs/rendering.md). Each kind is a library call of render/.

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include "cli/commands.h"
#include "cli/match_flags.h"
#include "cli/options.h"
#include "common/error.h"
#include "db/database.h"
#include "db/eval.h"
#include "db/matrix.h"
#include "db/query.h"
#include "db/search.h"
#include "match/correspond.h"
#include "match/match.h"
#include "mesh/io.h"
#include "reeb/pipeline.h"
#include "render/plot.h"
#include "render/render.h"

namespace topomatch::cli {

std::vector<Entry> entries_with_unique_names(const Database& db, Descriptor descriptor);  // cmd_matrix.cpp

namespace {

namespace fs = std::filesystem;

/// Options every kind shares.
struct Common {
  std::string output;
  std::optional<int> width, height;  // unset: the kind's default
  double yaw = 30, pitch = 20;
  bool principal_axes = true;
  double font_size = 0;       // 0: the kind's default
};

void add_common(CLI::App* cmd, Common& c) {
  cmd->add_option("-o,--output", c.output, "PNG file to write")->required();
  cmd->add_option("--width", c.width, "Picture width in pixels (default depends on the kind)");
  cmd->add_option("--height", c.height, "Picture height in pixels (default depends on the kind)");
  cmd->add_option("--font-size", c.font_size, "Text size in pixels");
}

void add_view(CLI::App* cmd, Common& c) {
  cmd->add_option("--yaw", c.yaw, "View direction: degrees around the vertical axis")->capture_default_str();
  cmd->add_option("--pitch", c.pitch, "View direction: degrees above the horizon")->capture_default_str();
  cmd->add_flag("!--no-principal-axes", c.principal_axes,
                "View the mesh as stored instead of turned to its principal axes first");
}

RenderOptions view_options(const Common& c, int default_w, int default_h) {
  RenderOptions o;
  o.width = c.width.value_or(default_w);
  o.height = c.height.value_or(default_h);
  o.yaw_degrees = c.yaw;
  o.pitch_degrees = c.pitch;
  o.principal_axes = c.principal_axes;
  if (c.font_size > 0) o.font_size = c.font_size;
  check_image_size(o.width, o.height, "render");
  return o;
}

void write(const Common& c, const Image& image) {
  write_png(c.output, image);
  std::printf("%s", fmt::format("{}: {} x {} PNG\n", c.output, image.width, image.height).c_str());
  std::fflush(stdout);
}

void require_file(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(fmt::format("{}: no such file", path));
}

// A triangle's part id: the index of the first corresponding pair holding it.
std::vector<std::int32_t> part_ids(std::size_t triangles, const std::vector<PartPair>& pairs, bool r_side) {
  std::vector<std::int32_t> ids(triangles, -1);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    for (std::uint32_t t : r_side ? pairs[k].r_triangles : pairs[k].s_triangles) {
      if (t < triangles && ids[t] < 0) ids[t] = static_cast<std::int32_t>(k);
    }
  }
  return ids;
}

// Points of a PR curve from `topomatch eval --json` output ("pr": {"recall":
// [...], "precision": [...]} or "pr": [{"recall": r, "precision": p}, ...])
// or from its --pr-out TSV ("recall<TAB>precision" rows).
PrCurve read_pr_curve(const std::string& path) {
  require_file(path);
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  PrCurve curve;
  curve.label = model_name(path);
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && text[first] == '{') {
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {
      throw InputError(fmt::format("{}: not valid JSON: {}", path, e.what()));
    }
    if (!j.contains("pr")) throw InputError(fmt::format("{}: no \"pr\" field (write it with topomatch eval --json)", path));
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
    if (j.contains("descriptor") && j["descriptor"].is_string()) {
      curve.label += " (" + j["descriptor"].get<std::string>() + ")";
    }
  } else {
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
  if (curve.points.empty()) throw InputError(fmt::format("{}: no precision-recall points", path));
  return curve;
}

}  // namespace

void add_render_command(CLI::App& app, Registry& registry) {
  CLI::App* render = app.add_subcommand("render", "Draw pictures (PNG): mu, mrg, parts, sheet, matrix, pr");
  render->require_subcommand(1);
  auto actions = std::make_shared<std::map<const CLI::App*, std::function<void()>>>();

  {  // mu MESH
    struct Args {
      std::string mesh;
      std::uint32_t contours = 16;
      Common common;
      PipelineOptions pipeline;
    };
    auto args = std::make_shared<Args>();
    CLI::App* cmd = render->add_subcommand("mu", "mu_n on the mesh, red (low) to blue (high), range boundaries as contours");
    cmd->add_option("MESH", args->mesh, "Mesh file")->required();
    cmd->add_option("--contours", args->contours, "Number K of equal mu_n ranges whose K - 1 boundaries are drawn")
        ->capture_default_str();
    add_common(cmd, args->common);
    add_view(cmd, args->common);
    add_pipeline_flags(*cmd, args->pipeline);
    (*actions)[cmd] = [args] {
      const RenderOptions o = view_options(args->common, 800, 600);
      PipelineResult r = build_mrg_from_file(args->mesh, args->pipeline);
      write(args->common, render_scalar(r.mesh, r.mrg.vertex_mu_n, args->contours, o));
    };
  }
  {  // mrg MESH --level L
    struct Args {
      std::string mesh;
      std::uint32_t level = 3;
      Common common;
      PipelineOptions pipeline;
    };
    auto args = std::make_shared<Args>();
    CLI::App* cmd = render->add_subcommand("mrg", "One MRG level over the mesh: tinted T-sets, R-nodes and R-edges");
    cmd->add_option("MESH", args->mesh, "Mesh file")->required();
    cmd->add_option("--level", args->level, "Level to draw: 0 (coarsest) to rnum - 1 (finest)")->capture_default_str();
    add_common(cmd, args->common);
    add_view(cmd, args->common);
    add_pipeline_flags(*cmd, args->pipeline);
    (*actions)[cmd] = [args] {
      const RenderOptions o = view_options(args->common, 800, 600);
      if (args->level >= args->pipeline.rnum) {
        throw InputError(fmt::format("render mrg: level {} does not exist (levels are 0 to {} with --rnum {})",
                                     args->level, args->pipeline.rnum - 1, args->pipeline.rnum));
      }
      PipelineResult r = build_mrg_from_file(args->mesh, args->pipeline);
      write(args->common, render_graph(r.mesh, graph_view(r.mrg, r.mesh, args->level), o));
    };
  }
  {  // parts A B
    struct Args {
      std::string a, b;
      Common common;
      PipelineOptions pipeline;
      MatchOptions match;
    };
    auto args = std::make_shared<Args>();
    CLI::App* cmd = render->add_subcommand("parts", "Two meshes side by side, matched parts in the same colour");
    cmd->add_option("A", args->a, "First mesh file")->required();
    cmd->add_option("B", args->b, "Second mesh file")->required();
    add_common(cmd, args->common);
    add_view(cmd, args->common);
    add_pipeline_flags(*cmd, args->pipeline);
    add_match_flags(*cmd, args->match);
    (*actions)[cmd] = [args] {
      const RenderOptions o = view_options(args->common, 1200, 600);
      PipelineResult a = build_mrg_from_file(args->a, args->pipeline);
      PipelineResult b = build_mrg_from_file(args->b, args->pipeline);
      const MatchResult m = match(a.mrg, b.mrg, args->match);
      const std::vector<PartPair> pairs = correspond_parts(a.mrg, b.mrg, m);
      const std::string caption_b = fmt::format("{}\nSIM {:.3f}, {} matched parts", model_name(args->b), m.similarity,
                                                pairs.size());
      write(args->common, render_correspondence(a.mesh, part_ids(a.mesh.triangle_count(), pairs, true), b.mesh,
                                                part_ids(b.mesh.triangle_count(), pairs, false), o,
                                                model_name(args->a) + "\n ", caption_b));
    };
  }
  {  // sheet QUERY (--db FILE -k N | --list FILE)
    struct Args {
      std::string query, db, list, descriptor = "mrg";
      std::size_t k = 8;
      int columns = 4;
      Common common;
    };
    auto args = std::make_shared<Args>();
    CLI::App* cmd = render->add_subcommand("sheet", "A search result sheet: the query and its top k with similarities");
    cmd->add_option("QUERY", args->query, "Mesh file, or the name of a model in the database")->required();
    auto* db_opt = cmd->add_option("--db", args->db, "Database to search");
    auto* list_opt = cmd->add_option("--list", args->list, "Instead of --db: a TSV of result mesh paths and similarities");
    db_opt->excludes(list_opt);
    cmd->add_option("-k", args->k, "Number of results")->check(CLI::PositiveNumber)->capture_default_str();
    cmd->add_option("--columns", args->columns, "Results per row")->capture_default_str();
    cmd->add_option("--descriptor", args->descriptor, "Descriptor to compare (with --db)")
        ->check(CLI::IsMember({"mrg", "d2"}))
        ->capture_default_str();
    add_common(cmd, args->common);
    add_view(cmd, args->common);
    (*actions)[cmd] = [args] {
      if (args->db.empty() == args->list.empty()) throw InputError("render sheet: give one of --db or --list");
      SheetOptions s;
      s.columns = args->columns;
      s.view = view_options(args->common, 1100, 800);
      // (path, caption) of the query and of each result, in rank order.
      std::string query_path = args->query, query_caption = model_name(args->query);
      std::vector<std::pair<std::string, std::string>> shown;
      if (!args->db.empty()) {
        const Descriptor descriptor = parse_descriptor(args->descriptor);
        Database db = Database::open(args->db);
        std::vector<Entry> entries = db.load_entries(descriptor);
        const Query query = resolve_query(args->query, entries, descriptor, db.params());
        std::error_code ec;
        if (!fs::is_regular_file(args->query, ec)) {
          const auto it = std::find_if(entries.begin(), entries.end(), [&](const Entry& e) { return e.name == args->query; });
          if (it == entries.end()) throw InputError(fmt::format("render sheet: {}: no such file or model", args->query));
          query_path = it->path;
        } else if (is_mrg_path(args->query)) {
          throw InputError(fmt::format("render sheet: {}: an MRG file has no mesh to draw; give the mesh", args->query));
        }
        SearchOptions so;
        so.k = args->k;
        const SearchResult r = search(query, entries, descriptor, so);
        for (std::size_t i = 0; i < r.hits.size(); ++i) {
          const Entry& e = entries[r.hits[i].entry];
          shown.emplace_back(e.path, fmt::format("#{} {}\n{:.4f}", i + 1, e.name, r.hits[i].similarity));
        }
        s.title = fmt::format("query: {} ({}, {})", query_caption, args->descriptor, model_name(args->db));
      } else {
        require_file(args->list);
        std::ifstream in(args->list);
        std::string line;
        std::size_t number = 0;
        while (std::getline(in, line) && shown.size() < args->k) {
          ++number;
          if (!line.empty() && line.back() == '\r') line.pop_back();
          if (line.empty() || line[0] == '#') continue;
          const auto tab = line.find('\t');
          if (tab == std::string::npos) {
            throw InputError(fmt::format("{}:{}: expected \"mesh path<TAB>similarity\"", args->list, number));
          }
          const std::string path = line.substr(0, tab);
          double sim = 0;
          try {
            std::size_t used = 0;
            sim = std::stod(line.substr(tab + 1), &used);
            if (used != line.size() - tab - 1) throw std::invalid_argument("trailing text");
          } catch (const std::exception&) {
            throw InputError(fmt::format("{}:{}: the similarity is not a number", args->list, number));
          }
          shown.emplace_back(path, fmt::format("#{} {}\n{:.4f}", shown.size() + 1, model_name(path), sim));
        }
        s.title = fmt::format("query: {}", query_caption);
      }
      // The largest thumbnails that fit the requested size.
      int lo = 16, hi = 2048;
      auto fits = [&](int thumb) {
        s.thumbnail_size = thumb;
        const auto [w, h] = sheet_size(shown.size(), s);
        return w <= s.view.width && h <= s.view.height;
      };
      if (!fits(lo)) {
        throw InputError(fmt::format("render sheet: {} x {} pixels cannot hold {} results", s.view.width,
                                     s.view.height, shown.size()));
      }
      while (lo < hi) {
        const int mid = (lo + hi + 1) / 2;
        if (fits(mid)) lo = mid;
        else hi = mid - 1;
      }
      s.thumbnail_size = lo;
      const SheetEntry query{load_mesh(query_path), query_caption};
      std::vector<SheetEntry> results;
      for (const auto& [path, caption] : shown) results.push_back({load_mesh(path), caption});
      write(args->common, render_sheet(query, results, s));
    };
  }
  {  // matrix (--db FILE | --matrix TSV) [--classes F.cla]
    struct Args {
      std::string db, matrix, classes, descriptor = "mrg", title;
      double floor = 0.75;
      Common common;
    };
    auto args = std::make_shared<Args>();
    CLI::App* cmd = render->add_subcommand("matrix", "A similarity matrix, darker = more similar, class dividers");
    auto* db_opt = cmd->add_option("--db", args->db, "Database to compare all pairs of");
    auto* m_opt = cmd->add_option("--matrix", args->matrix, "Similarity matrix TSV from `topomatch matrix`");
    db_opt->excludes(m_opt);
    cmd->add_option("--classes", args->classes, "PSB .cla classification: orders models by class, draws dividers");
    cmd->add_option("--floor", args->floor, "Similarities below this are white (paper Figure 15: 0.75)")
        ->capture_default_str();
    cmd->add_option("--descriptor", args->descriptor, "Descriptor to compare (with --db)")
        ->check(CLI::IsMember({"mrg", "d2"}))
        ->capture_default_str();
    cmd->add_option("--title", args->title, "Title drawn above the matrix");
    add_common(cmd, args->common);
    (*actions)[cmd] = [args] {
      if (args->db.empty() == args->matrix.empty()) throw InputError("render matrix: give one of --db or --matrix");
      MatrixOptions o;
      o.width = args->common.width.value_or(o.width);
      o.height = args->common.height.value_or(o.height);
      if (args->common.font_size > 0) o.font_size = args->common.font_size;
      o.floor = args->floor;
      o.title = args->title;
      check_image_size(o.width, o.height, "render matrix");
      SimilarityMatrix m;
      if (!args->matrix.empty()) {
        require_file(args->matrix);
        m = read_matrix_tsv(args->matrix);
      } else {
        const Descriptor descriptor = parse_descriptor(args->descriptor);
        Database db = Database::open(args->db);
        m = similarity_matrix(entries_with_unique_names(db, descriptor), descriptor);
      }
      // Order by class (in .cla order, then model order), unclassified last by name.
      const std::size_t n = m.size();
      std::vector<std::size_t> order(n);
      std::vector<std::string> class_of(n);
      std::vector<std::pair<std::size_t, std::size_t>> rank(n, {SIZE_MAX, 0});
      if (!args->classes.empty()) {
        require_file(args->classes);
        const Classification cla = read_cla(args->classes);
        std::map<std::string, std::pair<std::size_t, std::size_t>> where;
        for (std::size_t c = 0; c < cla.classes.size(); ++c) {
          for (std::size_t i = 0; i < cla.classes[c].models.size(); ++i) where[cla.classes[c].models[i]] = {c, i};
        }
        for (std::size_t i = 0; i < n; ++i) {
          const auto it = where.find(m.names[i]);
          if (it != where.end()) {
            rank[i] = it->second;
            class_of[i] = cla.classes[it->second.first].name;
          } else {
            class_of[i] = "(unclassified)";
          }
        }
      }
      for (std::size_t i = 0; i < n; ++i) order[i] = i;
      std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
        return std::tie(rank[x], m.names[x]) < std::tie(rank[y], m.names[y]);
      });
      std::vector<std::vector<double>> values(n, std::vector<double>(n));
      std::vector<std::string> names(n), classes;
      for (std::size_t i = 0; i < n; ++i) {
        names[i] = m.names[order[i]];
        if (!args->classes.empty()) classes.push_back(class_of[order[i]]);
        for (std::size_t j = 0; j < n; ++j) values[i][j] = m.at(order[i], order[j]);
      }
      write(args->common, render_matrix(values, names, classes, o));
    };
  }
  {  // pr RESULT...
    struct Args {
      std::vector<std::string> inputs, labels;
      std::string title = "Precision-recall";
      Common common;
    };
    auto args = std::make_shared<Args>();
    CLI::App* cmd = render->add_subcommand("pr", "Precision-recall curves from `topomatch eval --json` outputs");
    cmd->add_option("RESULTS", args->inputs, "eval --json outputs (or --pr-out TSVs), one curve each")->required();
    cmd->add_option("--label", args->labels, "Curve labels, one per input (default: file name and descriptor)");
    cmd->add_option("--title", args->title, "Title")->capture_default_str();
    add_common(cmd, args->common);
    (*actions)[cmd] = [args] {
      PrOptions o;
      o.width = args->common.width.value_or(o.width);
      o.height = args->common.height.value_or(o.height);
      if (args->common.font_size > 0) o.font_size = args->common.font_size;
      o.title = args->title;
      check_image_size(o.width, o.height, "render pr");
      if (!args->labels.empty() && args->labels.size() != args->inputs.size()) {
        throw InputError(fmt::format("render pr: {} labels for {} inputs", args->labels.size(), args->inputs.size()));
      }
      std::vector<PrCurve> curves;
      for (std::size_t i = 0; i < args->inputs.size(); ++i) {
        curves.push_back(read_pr_curve(args->inputs[i]));
        if (!args->labels.empty()) curves.back().label = args->labels[i];
      }
      write(args->common, render_pr(curves, o));
    };
  }

  registry[render] = [render, actions] {
    for (const CLI::App* sub : render->get_subcommands()) actions->at(sub)();
  };
}

}  // namespace topomatch::cli
