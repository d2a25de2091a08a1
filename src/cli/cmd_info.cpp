// topomatch info MESH_OR_MRG [--json]: what a user wants to know about a model's MRG.

#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/options.h"
#include "reeb/mrg_io.h"
#include "reeb/pipeline.h"

namespace topomatch::cli {
namespace {

struct LevelSummary {
  std::size_t nodes = 0, edges = 0, components = 0;
};

// Connected components of one level's graph, for its cycle rank E - V + C.
std::vector<LevelSummary> summarize_levels(const Mrg& mrg) {
  std::vector<LevelSummary> levels(mrg.rnum());
  std::vector<std::uint32_t> root(mrg.node_count());
  for (std::uint32_t i = 0; i < root.size(); ++i) root[i] = i;
  auto find = [&](std::uint32_t x) {
    while (root[x] != x) x = root[x] = root[root[x]];
    return x;
  };
  for (const REdge& e : mrg.edges) {
    ++levels[mrg.node(e.lower).level].edges;
    root[find(e.lower.value)] = find(e.upper.value);
  }
  for (std::uint32_t i = 0; i < root.size(); ++i) {
    LevelSummary& level = levels[mrg.nodes[i].level];
    ++level.nodes;
    if (find(i) == i) ++level.components;
  }
  return levels;
}

}  // namespace

void add_info_command(CLI::App& app, Registry& registry) {
  struct Args {
    std::string input;
    bool json = false;
    PipelineOptions pipeline;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("info", "Describe a mesh's MRG (built on the fly) or an MRG file");
  cmd->add_option("INPUT", args->input, "Mesh file or MRG file (.tmrg, .json)")->required();
  cmd->add_flag("--json", args->json, "Print one JSON object");
  add_pipeline_flags(*cmd, args->pipeline);
  registry[cmd] = [args] {
    Stopwatch total;
    Mrg mrg;
    StageTimes times;
    if (is_mrg_path(args->input)) {
      Stopwatch watch;
      mrg = load_mrg(args->input);
      times.add("load", watch.lap());
    } else {
      PipelineResult result = build_mrg_from_file(args->input, args->pipeline);
      mrg = std::move(result.mrg);
      times = std::move(result.times);
    }
    times.add("total", total.lap());
    std::vector<LevelSummary> levels = summarize_levels(mrg);
    const MeshStats& s = mrg.stats;
    if (args->json) {
      nlohmann::json out = to_json(s);
      out["input"] = args->input;
      out["params"] = to_json(mrg.params);
      out["nodes"] = mrg.node_count();
      out["cross_level_edges"] = mrg.cross_edges.size();
      nlohmann::json list = nlohmann::json::array();
      for (std::size_t l = 0; l < levels.size(); ++l)
        list.push_back({{"level", l},
                        {"nodes", levels[l].nodes},
                        {"edges", levels[l].edges},
                        {"components", levels[l].components},
                        {"cycle_rank", levels[l].edges + levels[l].components - levels[l].nodes}});
      out["levels"] = std::move(list);
      out["time_ms"] = to_json(times);
      fmt::print("{}\n", out.dump(2));
      return;
    }
    fmt::print("{}\n", args->input);
    fmt::print("  mesh: {} vertices, {} triangles, {} component(s), area {:.6g}\n", s.vertices, s.triangles,
               s.components, s.area);
    fmt::print("  cleaning: {} vertices welded, {} triangles dropped\n", s.welded_vertices, s.dropped_triangles);
    fmt::print("  preprocessing: {} vertices after resampling, {} short-cut edges, {} base vertices\n",
               s.vertices_resampled, s.shortcut_edges, s.base_vertices);
    fmt::print("  MRG: rnum {}, {} R-nodes, {} R-edges, {} cross-level R-edges\n", mrg.rnum(), mrg.node_count(),
               mrg.edges.size(), mrg.cross_edges.size());
    fmt::print("  {:>5} {:>7} {:>7} {:>10} {:>10}\n", "level", "ranges", "nodes", "R-edges", "cycles");
    for (std::size_t l = 0; l < levels.size(); ++l)
      fmt::print("  {:>5} {:>7} {:>7} {:>10} {:>10}\n", l, std::size_t{1} << l, levels[l].nodes, levels[l].edges,
                 levels[l].edges + levels[l].components - levels[l].nodes);
    fmt::print("  time:");
    for (const auto& [name, ms] : times.stages) fmt::print(" {} {:.1f} ms,", name, ms);
    fmt::print("\n");
  };
}

}  // namespace topomatch::cli
