// Retrieval quality and matching time together, for one set of matching
// options over a labelled collection: the statistics of `topomatch eval`
// (NN, FT, ST, E, DCG, mAP), the median SIM of same-class and other-class
// pairs, the share of each level's 1/rnum that same-class pairs match, and
// CPU time per pair. Prints figures; never a pass/fail verdict.
//
//   bench_retrieval [MATCH FLAGS] [DIR [CLA]]
//     DIR   meshes (*.off, *.off.gz, ...; model name = file name up to the first '.'),
//           default ../shared/data/watertight-train; CLA default DIR/classes.cla
//     --matched-adjacency  --labels every_path|in_nlist|one_step|prefer|none
//     --unpack-removed  --drift-credit  --drift-reach R  --drift-wide-from L  --drift-either-edge
//     -w W  --no-boundary-sets   (matching)
//     --rnum R  --area-bins B                       (MRG construction; other caches per setting)
//   TOPOMATCH_MRG_CACHE=folder   load/save the built MRGs there (<name>.tmrg)

#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include "bench_util.h"
#include "common/error.h"
#include "db/eval.h"
#include "match/match.h"
#include "reeb/mrg_io.h"
#include "reeb/pipeline.h"

namespace fs = std::filesystem;
using namespace topomatch;

using bench::quantile;
using bench::thread_us;

namespace {

std::string model_name_of(const fs::path& p) {
  const std::string f = p.filename().string();
  return f.substr(0, f.find('.'));
}

bool is_mesh(const fs::path& p) {
  const std::string f = p.filename().string();
  for (const char* ext : {".off", ".obj", ".ply", ".stl"})
    if (f.ends_with(ext) || f.ends_with(std::string(ext) + ".gz")) return true;
  return false;
}

struct Collection {
  std::vector<std::string> names;
  std::vector<Mrg> mrgs;
};

Collection load_collection(const fs::path& dir, const PipelineOptions& opt) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (is_mesh(e.path())) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  const char* cache_env = std::getenv("TOPOMATCH_MRG_CACHE");
  const fs::path cache = cache_env ? fs::path(cache_env) : fs::path();
  if (!cache.empty()) fs::create_directories(cache);
  Collection out;
  out.mrgs.resize(files.size());
  for (const auto& f : files) out.names.push_back(model_name_of(f));
  tbb::parallel_for(std::size_t{0}, files.size(), [&](std::size_t i) {
    const fs::path cached = cache.empty() ? fs::path() : cache / (out.names[i] + ".tmrg");
    if (!cached.empty() && fs::exists(cached)) {
      out.mrgs[i] = load_mrg(cached);
      return;
    }
    out.mrgs[i] = build_mrg_from_file(files[i], opt).mrg;
    if (!cached.empty()) save_mrg(cached, out.mrgs[i], false);
  });
  return out;
}

LabelRule parse_label_rule(const std::string& s) {
  const std::map<std::string, LabelRule> rules{{"every_path", LabelRule::every_path},
                                               {"in_nlist", LabelRule::in_nlist},
                                               {"one_step", LabelRule::one_step},
                                               {"prefer", LabelRule::prefer},
                                               {"none", LabelRule::none}};
  const auto it = rules.find(s);
  if (it == rules.end()) throw InputError("unknown --labels " + s);
  return it->second;
}

struct Args {
  MatchOptions options;
  PipelineOptions pipeline;
  fs::path dir = fs::path(TOPOMATCH_SOURCE_DIR) / "../shared/data/watertight-train";
  fs::path cla;
  std::string label;
};

Args parse_args(int argc, char** argv) {
  Args a;
  a.pipeline.keep_parts = false;
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw InputError(s + " needs a value");
      return argv[++i];
    };
    if (s == "--matched-adjacency") a.options.matched_adjacency = true;
    else if (s == "--unpack-removed") a.options.unpack_removed = true;
    else if (s == "--drift-credit") a.options.drift_credit = true;
    else if (s == "--no-boundary-sets") a.options.boundary_sets = false;
    else if (s == "--labels") a.options.label_rule = parse_label_rule(next());
    else if (s == "-w") a.options.w = std::stod(next());
    else if (s == "--bin-weight") a.options.bin_weight = std::stod(next());
    else if (s == "--drift-reach") a.options.drift_reach = std::stod(next());
    else if (s == "--drift-wide-from") a.options.drift_wide_from = static_cast<std::uint32_t>(std::stoul(next()));
    else if (s == "--drift-either-edge") a.options.drift_either_edge = true;
    else if (s == "--area-bins") a.pipeline.area_bins = static_cast<std::uint32_t>(std::stoul(next()));
    else if (s == "--rnum") a.pipeline.rnum = static_cast<std::uint32_t>(std::stoul(next()));
    else positional.push_back(s);
    if (s.starts_with("-"))
      a.label += (a.label.empty() ? "" : " ") + s +
                 (s == "--labels" || s == "-w" || s == "--rnum" || s == "--area-bins" || s == "--bin-weight" ||
                          s == "--drift-reach" || s == "--drift-wide-from"
                      ? " " + std::string(argv[i])
                      : "");
  }
  if (!positional.empty()) a.dir = positional[0];
  a.cla = positional.size() > 1 ? fs::path(positional[1]) : a.dir / "classes.cla";
  if (a.label.empty()) a.label = "paper";
  return a;
}

}  // namespace

int main(int argc, char** argv) try {
  const Args args = parse_args(argc, argv);
  const Collection col = load_collection(args.dir, args.pipeline);
  const Classification classes = read_cla(args.cla);
  std::map<std::string, std::size_t> class_of;
  for (std::size_t c = 0; c < classes.classes.size(); ++c)
    for (const auto& m : classes.classes[c].models) class_of[m] = c;
  std::vector<PreparedMrg> prepared;
  for (std::size_t i = 0; i < col.mrgs.size(); ++i) prepared.emplace_back(col.mrgs[i], col.names[i]);
  const std::size_t n = prepared.size();
  const std::uint32_t rnum = n ? prepared[0].rnum() : 1;

  SimilarityMatrix matrix;
  matrix.names = col.names;
  matrix.values.assign(n * n, 0.0);
  std::vector<double> us(n * n, -1.0);
  // Per level, the sum of matched sims over same-class pairs.
  std::vector<std::vector<double>> level_sim(n, std::vector<double>(rnum, 0.0));
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
    MatchScratch scratch;
    for (std::size_t j = i; j < n; ++j) {
      const double c0 = thread_us();
      const double sim = similarity(prepared[i], prepared[j], args.options, scratch);
      if (j > i) us[i * n + j] = thread_us() - c0;
      matrix.at(i, j) = matrix.at(j, i) = sim;
      const auto ci = class_of.find(col.names[i]), cj = class_of.find(col.names[j]);
      if (j > i && ci != class_of.end() && cj != class_of.end() && ci->second == cj->second) {
        const MatchResult r = match(prepared[i], prepared[j], args.options, scratch);
        for (const auto& p : r.pairs) level_sim[i][p.level] += p.sim;
      }
    }
  });
  const EvalResult ev = evaluate(matrix, classes);
  std::vector<double> same, other, times;
  std::vector<double> level_total(rnum, 0.0);
  double same_pairs = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint32_t l = 0; l < rnum; ++l) level_total[l] += level_sim[i][l];
    for (std::size_t j = i + 1; j < n; ++j) {
      times.push_back(us[i * n + j]);
      const auto ci = class_of.find(col.names[i]), cj = class_of.find(col.names[j]);
      if (ci == class_of.end() || cj == class_of.end()) continue;
      (ci->second == cj->second ? same : other).push_back(matrix.at(i, j));
      same_pairs += ci->second == cj->second;
    }
  }
  const auto& o = ev.overall;
  fmt::print(
      "{:<40} NN {:.3f} FT {:.3f} ST {:.3f} E {:.3f} DCG {:.3f} mAP {:.3f} | SIM same-class median {:.3f}, "
      "min {:.3f}, other {:.3f} max {:.3f} | us/pair median {:.1f} mean {:.1f} max {:.0f}\n",
      args.label, o.nn, o.ft, o.st, o.e, o.dcg, o.map, quantile(same, 0.5), quantile(same, 0.0), quantile(other, 0.5),
      quantile(other, 1.0), quantile(times, 0.5),
      std::accumulate(times.begin(), times.end(), 0.0) / std::max<std::size_t>(1, times.size()), quantile(times, 1.0));
  fmt::print("  same-class matched share of 1/rnum per level:");
  for (std::uint32_t l = 0; l < rnum; ++l) fmt::print(" {:.3f}", level_total[l] * rnum / std::max(1.0, same_pairs));
  fmt::print("\n");
  return 0;
} catch (const std::exception& e) {
  fmt::print(stderr, "bench_retrieval: {}\n", e.what());
  return 1;
}
