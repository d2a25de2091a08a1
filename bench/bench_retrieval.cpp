// Retrieval quality and matching time together, for one set of matching
// options over a labelled collection: the statistics of `topomatch eval`
// (NN, FT, ST, E, DCG, mAP), the median SIM of same-class and other-class
// pairs, the share of each level's 1/rnum that same-class pairs match, and
// CPU time per pair. Prints figures; never a pass/fail verdict.
//
//   bench_retrieval [MATCH FLAGS] [DIR [CLA]]
//     DIR   meshes (*.off, *.off.gz, ...; model name = file name up to the first '.'),
//           default ../shared/data/watertight-train; CLA default DIR/classes.cla
//     --preset NAME        start from a preset (db/preset.h; default: the library's
//                          defaults, which are the paper's); the other flags change it
//     --descriptor d2      D2 histograms of the mesh files instead (as topomatch index)
//     --classes            also per class: NN, FT, mAP, median same-class SIM, the
//                          closest other class by median SIM and where NN misses go
//     --matched-adjacency  --[no-]matched-presence  --max-exhaustive-set N
//     --labels every_path|in_nlist|one_step|prefer|none
//     --unpack-removed  --drift-credit  --drift-reach R  --drift-wide-from L  --drift-either-edge
//     -w W  --no-boundary-sets   (matching)
//     --rnum R  --area-bins B  --fill-holes X       (MRG construction; other caches per setting)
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
#include "db/preset.h"
#include "descriptors/d2.h"
#include "match/match.h"
#include "mesh/io.h"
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
  std::vector<D2Histogram> d2;  // with --descriptor d2, instead of mrgs
};

std::vector<fs::path> mesh_files(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (is_mesh(e.path())) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

Collection load_d2(const fs::path& dir) {
  const std::vector<fs::path> files = mesh_files(dir);
  Collection out;
  out.d2.resize(files.size());
  for (const auto& f : files) out.names.push_back(model_name_of(f));
  for (std::size_t i = 0; i < files.size(); ++i) out.d2[i] = d2_histogram(load_mesh(files[i]), {}, files[i].string());
  return out;
}

Collection load_collection(const fs::path& dir, const PipelineOptions& opt) {
  const std::vector<fs::path> files = mesh_files(dir);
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
  bool d2 = false;
  bool per_class = false;
  fs::path dir = fs::path(TOPOMATCH_SOURCE_DIR) / "../shared/data/watertight-train";
  fs::path cla;
  std::string label;
};

Args parse_args(int argc, char** argv) {
  Args a;
  for (int i = 1; i + 1 < argc; ++i)  // the preset first, whatever its place, so that other flags change it
    if (std::string(argv[i]) == "--preset") {
      const Configuration c = preset_configuration(argv[i + 1]);
      a.options = c.match;
      a.pipeline = c.pipeline;
    }
  a.pipeline.keep_parts = false;
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw InputError(s + " needs a value");
      return argv[++i];
    };
    if (s == "--matched-adjacency") a.options.matched_adjacency = true;
    else if (s == "--matched-presence") a.options.matched_presence = true;
    else if (s == "--no-matched-presence") a.options.matched_presence = false;
    else if (s == "--max-exhaustive-set") a.options.max_exhaustive_set = static_cast<std::uint32_t>(std::stoul(next()));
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
    else if (s == "--fill-holes") a.pipeline.fill_holes = std::stod(next());
    else if (s == "--preset") next();
    else if (s == "--descriptor") {
      if (next() != "d2") throw InputError("--descriptor: only d2 (the MRG is the default)");
      a.d2 = true;
    } else if (s == "--classes") a.per_class = true;
    else positional.push_back(s);
    if (s.starts_with("-") && s != "--classes")
      a.label += (a.label.empty() ? "" : " ") + s +
                 (s == "--labels" || s == "-w" || s == "--rnum" || s == "--area-bins" || s == "--fill-holes" ||
                          s == "--bin-weight" || s == "--drift-reach" || s == "--max-exhaustive-set" ||
                          s == "--drift-wide-from" || s == "--preset" || s == "--descriptor"
                      ? " " + std::string(argv[i])
                      : "");
  }
  if (!positional.empty()) a.dir = positional[0];
  a.cla = positional.size() > 1 ? fs::path(positional[1]) : a.dir / "classes.cla";
  if (a.label.empty()) a.label = "paper";
  return a;
}

// Per class: the median SIM of its own pairs, the other class whose pairs with
// it have the highest median SIM, and where the class's NN misses go.
struct ClassSummary {
  double same = 0, closest = 0;
  std::size_t closest_class = 0;
  std::map<std::size_t, unsigned> nn_misses;  // other class -> queries whose nearest neighbour is of it
};

std::vector<ClassSummary> summarize(const SimilarityMatrix& m, const std::vector<std::size_t>& cls, std::size_t k) {
  const std::size_t n = m.names.size();
  std::vector<std::vector<std::vector<double>>> sims(k, std::vector<std::vector<double>>(k));
  std::vector<ClassSummary> out(k);
  for (std::size_t i = 0; i < n; ++i) {
    if (cls[i] >= k) continue;
    std::size_t best = n;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i || cls[j] >= k) continue;
      if (j > i) sims[std::min(cls[i], cls[j])][std::max(cls[i], cls[j])].push_back(m.at(i, j));
      // As db/eval: ties by name.
      if (best == n || m.at(i, j) > m.at(i, best) || (m.at(i, j) == m.at(i, best) && m.names[j] < m.names[best]))
        best = j;
    }
    if (best < n && cls[best] != cls[i]) ++out[cls[i]].nn_misses[cls[best]];
  }
  for (std::size_t c = 0; c < k; ++c) {
    out[c].same = quantile(sims[c][c], 0.5);
    out[c].closest = -1;
    for (std::size_t d = 0; d < k; ++d) {
      if (d == c) continue;
      const double med = quantile(sims[std::min(c, d)][std::max(c, d)], 0.5);
      if (med > out[c].closest) out[c].closest = med, out[c].closest_class = d;
    }
  }
  return out;
}

void print_classes(const EvalResult& ev, const Classification& classes, const std::vector<ClassSummary>& sum) {
  fmt::print("  {:<12} {:>5} {:>5} {:>5} {:>6} {:>6} {:>7}  closest other class; NN misses\n", "class", "NN", "FT",
             "mAP", "same", "other", "margin");
  for (std::size_t c = 0; c < sum.size(); ++c) {
    const std::string& name = classes.classes[c].name;
    const auto it = std::find(ev.class_names.begin(), ev.class_names.end(), name);
    if (it == ev.class_names.end()) continue;
    const RetrievalStats& r = ev.per_class[static_cast<std::size_t>(it - ev.class_names.begin())];
    std::string misses;
    for (const auto& [d, count] : sum[c].nn_misses)
      misses += fmt::format("{}{} {}", misses.empty() ? "" : ", ", classes.classes[d].name, count);
    fmt::print("  {:<12} {:.3f} {:.3f} {:.3f} {:6.3f} {:6.3f} {:+7.3f}  {}; {}\n", name, r.nn, r.ft, r.map, sum[c].same,
               sum[c].closest, sum[c].same - sum[c].closest, classes.classes[sum[c].closest_class].name,
               misses.empty() ? "-" : misses);
  }
}

}  // namespace

int main(int argc, char** argv) try {
  const Args args = parse_args(argc, argv);
  const Collection col = args.d2 ? load_d2(args.dir) : load_collection(args.dir, args.pipeline);
  const Classification classes = read_cla(args.cla);
  std::map<std::string, std::size_t> class_of;
  for (std::size_t c = 0; c < classes.classes.size(); ++c)
    for (const auto& m : classes.classes[c].models) class_of[m] = c;
  std::vector<PreparedMrg> prepared;
  for (std::size_t i = 0; i < col.mrgs.size(); ++i) prepared.emplace_back(col.mrgs[i], col.names[i]);
  const std::size_t n = col.names.size();
  const std::uint32_t rnum = prepared.empty() ? 1 : prepared[0].rnum();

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
      const double sim =
          args.d2 ? d2_similarity(col.d2[i], col.d2[j]) : similarity(prepared[i], prepared[j], args.options, scratch);
      if (j > i) us[i * n + j] = thread_us() - c0;
      matrix.at(i, j) = matrix.at(j, i) = sim;
      const auto ci = class_of.find(col.names[i]), cj = class_of.find(col.names[j]);
      if (!args.d2 && j > i && ci != class_of.end() && cj != class_of.end() && ci->second == cj->second) {
        const MatchResult r = match(prepared[i], prepared[j], args.options, scratch);
        for (const auto& p : r.pairs) level_sim[i][p.level] += p.sim;
      }
    }
  });
  const EvalResult ev = evaluate(matrix, classes);
  std::vector<double> same, other, times;
  std::vector<double> level_total(rnum, 0.0);
  std::vector<std::size_t> cls(n, classes.classes.size());
  double same_pairs = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (const auto ci = class_of.find(col.names[i]); ci != class_of.end()) cls[i] = ci->second;
    for (std::uint32_t l = 0; l < rnum; ++l) level_total[l] += level_sim[i][l];
  }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      times.push_back(us[i * n + j]);
      if (cls[i] == classes.classes.size() || cls[j] == classes.classes.size()) continue;
      (cls[i] == cls[j] ? same : other).push_back(matrix.at(i, j));
      same_pairs += cls[i] == cls[j];
    }
  const std::vector<ClassSummary> sum = summarize(matrix, cls, classes.classes.size());
  std::vector<double> margins;
  for (const ClassSummary& c : sum) margins.push_back(c.same - c.closest);
  const auto& o = ev.overall;
  fmt::print(
      "{:<40} NN {:.3f} FT {:.3f} ST {:.3f} E {:.3f} DCG {:.3f} mAP {:.3f} | SIM same-class median {:.3f}, "
      "min {:.3f}, other {:.3f} max {:.3f} | class margin (median same - closest other) min {:+.3f} median {:+.3f} "
      "| us/pair median {:.1f} mean {:.1f} max {:.0f}\n",
      args.label, o.nn, o.ft, o.st, o.e, o.dcg, o.map, quantile(same, 0.5), quantile(same, 0.0), quantile(other, 0.5),
      quantile(other, 1.0), quantile(margins, 0.0), quantile(margins, 0.5), quantile(times, 0.5),
      std::accumulate(times.begin(), times.end(), 0.0) / std::max<std::size_t>(1, times.size()), quantile(times, 1.0));
  if (!args.d2) {
    fmt::print("  same-class matched share of 1/rnum per level:");
    for (std::uint32_t l = 0; l < rnum; ++l) fmt::print(" {:.3f}", level_total[l] * rnum / std::max(1.0, same_pairs));
    fmt::print("\n");
  }
  if (args.per_class) print_classes(ev, classes, sum);
  return 0;
} catch (const std::exception& e) {
  fmt::print(stderr, "bench_retrieval: {}\n", e.what());
  return 1;
}
