// SIM of generated articulated figures against their rest pose (issue 12's
// criterion: SIM >= 0.95 and every level's matched sim >= 90 % of 1/rnum),
// with where each level loses sim. For every character of mesh/articulated.h
// (one tessellation) the rest mesh's MRG is matched against each pose's MRG.
// Per level, 1/rnum - matched sim splits exactly into
//   - pair loss: 0.5 (sim(m, m) + sim(set, set)) - sim(m, set) of MPAIR
//     elements, of which "bins" is the part the area bins add (attribute_sim
//     of the sums minus the element's sim);
//   - half the self-sim of unmatched nodes of either side, by why they were
//     left: "orphan" (parent not matched, so never in NLIST), "no range" (the
//     parent's partners have no child of the node's range: range drift or a
//     T-set split in one MRG only), "taken" (such children exist, all matched
//     to other nodes).
// Prints figures; never a pass/fail verdict.
//
//   bench_poses [--seed N] [--poses N] [--preset NAME] [--rnum R] [--cache DIR] [--list] [MATCH FLAGS]
//     MATCH FLAGS: --drift-credit --no-drift-credit --drift-reach R --drift-wide-from L --drift-either-edge
//     --unpack-removed --no-matched-adjacency --[no-]matched-presence --max-exhaustive-set N
//     --labels RULE --bin-weight B -w W
//     --cache DIR: load/save MRGs there (<seed>-<class>-<pose>.tmrg, rest pose "r")
//     --list: one line per pose (default: only the poses that miss the criterion)
//     --dump CLASS:POSE[:LEVEL]: that pose's nodes of both MRGs from LEVEL (default 3) on, with
//       range, attributes, parent, MPAIR element and same-level neighbours, then MPAIR

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "common/error.h"
#include "db/preset.h"
#include "match/match.h"
#include "mesh/articulated.h"
#include "reeb/mrg_io.h"
#include "reeb/pipeline.h"

namespace fs = std::filesystem;
using namespace topomatch;

namespace {

struct Loss {
  double pair = 0, bins = 0, l_part = 0, orphan = 0, no_range = 0, taken = 0;
};

double self_sim(const Attribute& x, double w) { return w * x.a + (1 - w) * x.l; }

// Per level: matched sim and the parts of the loss (see the file comment).
void account(const Mrg& r, const Mrg& s, const MatchResult& res, double w, std::vector<double>& level_sim,
             std::vector<Loss>& loss) {
  const Mrg* g[2] = {&r, &s};
  std::vector<std::uint32_t> pair_of[2];
  for (int t = 0; t < 2; ++t) pair_of[t].assign(g[t]->node_count(), 0xffffffffu);
  for (std::uint32_t k = 0; k < res.pairs.size(); ++k) {
    const MatchedPair& p = res.pairs[k];
    Attribute a[2];
    for (int t = 0; t < 2; ++t)
      for (NodeId n : t == 0 ? p.r_nodes : p.s_nodes) {
        pair_of[t][n.index()] = k;
        a[t] += g[t]->node(n).attr;
      }
    level_sim[p.level] += p.sim;
    loss[p.level].pair += 0.5 * (self_sim(a[0], w) + self_sim(a[1], w)) - p.sim;
    loss[p.level].bins += attribute_sim(a[0], a[1], w) - p.sim;
    loss[p.level].l_part += (1 - w) * (0.5 * (a[0].l + a[1].l) - std::min(a[0].l, a[1].l));
  }
  for (int t = 0; t < 2; ++t) {
    const Mrg& gs = *g[t];
    const Mrg& go = *g[1 - t];
    for (std::uint32_t i = 0; i < gs.node_count(); ++i) {
      if (pair_of[t][i] != 0xffffffffu) continue;
      const RNode& n = gs.nodes[i];
      const double half = 0.5 * self_sim(n.attr, w);
      if (n.level == 0 || pair_of[t][n.parent.index()] == 0xffffffffu) {
        loss[n.level].orphan += half;
        continue;
      }
      const MatchedPair& p = res.pairs[pair_of[t][n.parent.index()]];
      bool any = false, free = false;
      for (NodeId q : t == 0 ? p.s_nodes : p.r_nodes)
        for (std::uint32_t c = go.child_offsets[q.index()]; c < go.child_offsets[q.index() + 1]; ++c) {
          const NodeId ch = go.children[c];
          if (go.node(ch).range != n.range) continue;
          any = true;
          free = free || pair_of[1 - t][ch.index()] == 0xffffffffu;
        }
      (any ? loss[n.level].taken : loss[n.level].no_range) += half;
      (void)free;
    }
  }
}

// --dump: every node of levels >= from of both MRGs, with its range, area
// share (of 1/rnum), mu_n span, parent and MPAIR element, then the elements.
void dump(const Mrg& r, const Mrg& s, const MatchResult& res, std::uint32_t from) {
  const Mrg* g[2] = {&r, &s};
  std::vector<std::uint32_t> pair_of[2];
  for (int t = 0; t < 2; ++t) pair_of[t].assign(g[t]->node_count(), 0xffffffffu);
  for (std::uint32_t k = 0; k < res.pairs.size(); ++k) {
    for (NodeId n : res.pairs[k].r_nodes) pair_of[0][n.index()] = k;
    for (NodeId n : res.pairs[k].s_nodes) pair_of[1][n.index()] = k;
  }
  const double unit = 1.0 / r.rnum();
  for (int t = 0; t < 2; ++t) {
    const std::uint32_t nb = g[t]->params.area_bins;
    fmt::print("{} level-0 bins:", t == 0 ? "rest" : "pose");
    for (std::uint32_t b = 0; b < nb; ++b) fmt::print(" {:.4f}", g[t]->area_bins[b] / unit);
    fmt::print("\n");
  }
  for (std::uint32_t l = from; l < r.rnum(); ++l)
    for (int t = 0; t < 2; ++t) {
      fmt::print("{} level {}:\n", t == 0 ? "rest" : "pose", l);
      for (std::uint32_t i = g[t]->level_begin(l); i < g[t]->level_end(l); ++i) {
        const RNode& n = g[t]->nodes[i];
        std::string up, down;
        for (const REdge& e : g[t]->edges) {
          if (e.lower.index() == i) up += fmt::format(" {}", e.upper.index());
          if (e.upper.index() == i) down += fmt::format(" {}", e.lower.index());
        }
        fmt::print("  {:>4} r{:>2} a {:.4f} l {:.4f} mu [{:.4f}, {:.4f}] parent {:>4} pair {:>4} | up{} | down{}\n", i,
                   n.range, n.attr.a / unit, n.attr.l / unit, n.mu_min, n.mu_max,
                   n.level ? static_cast<long>(n.parent.index()) : -1L,
                   pair_of[t][i] == 0xffffffffu ? -1L : static_cast<long>(pair_of[t][i]), up, down);
      }
    }
  for (std::uint32_t k = 0; k < res.pairs.size(); ++k) {
    const MatchedPair& p = res.pairs[k];
    if (p.level < from) continue;
    std::string a, b;
    for (NodeId n : p.r_nodes) a += fmt::format(" {}", n.index());
    for (NodeId n : p.s_nodes) b += fmt::format(" {}", n.index());
    fmt::print("pair {:>4} level {} sim {:.4f}: rest{} | pose{}\n", k, p.level, p.sim / unit, a, b);
  }
}

}  // namespace

int main(int argc, char** argv) try {
  ArticulatedOptions ao;
  ao.seed = 11;
  ao.poses_per_class = 10;
  ao.tessellations = 1;
  std::string preset(default_preset);
  std::uint32_t rnum_flag = 0;
  fs::path cache;
  bool list = false;
  std::string dump_class;
  int dump_pose = -1;
  std::uint32_t dump_from = 3;
  std::vector<std::string> match_flags;
  for (int i = 1; i < argc; ++i) {
    const std::string f = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw InputError(f + " needs a value");
      return argv[++i];
    };
    if (f == "--seed") ao.seed = std::stoull(next());
    else if (f == "--poses") ao.poses_per_class = static_cast<unsigned>(std::stoul(next()));
    else if (f == "--preset") preset = next();
    else if (f == "--rnum") rnum_flag = static_cast<std::uint32_t>(std::stoul(next()));
    else if (f == "--cache") cache = next();
    else if (f == "--list") list = true;
    else if (f == "--dump") {
      const std::string v = next();  // CLASS:POSE[:LEVEL]
      const auto c1 = v.find(':'), c2 = v.find(':', c1 + 1);
      dump_class = v.substr(0, c1);
      dump_pose = std::stoi(v.substr(c1 + 1, c2 - c1 - 1));
      if (c2 != std::string::npos) dump_from = static_cast<std::uint32_t>(std::stoul(v.substr(c2 + 1)));
    } else
      match_flags.push_back(f), (f == "--labels" || f == "--bin-weight" || f == "-w" || f == "--drift-reach" ||
                                 f == "--drift-wide-from" || f == "--max-exhaustive-set")
                                    ? match_flags.push_back(next())
                                    : void();
  }
  Configuration cfg = preset_configuration(preset);
  cfg.pipeline.keep_parts = false;
  if (rnum_flag != 0) cfg.pipeline.rnum = rnum_flag;
  for (std::size_t i = 0; i < match_flags.size(); ++i) {
    const std::string& f = match_flags[i];
    if (f == "--no-matched-adjacency") cfg.match.matched_adjacency = false;
    else if (f == "--matched-presence") cfg.match.matched_presence = true;
    else if (f == "--no-matched-presence") cfg.match.matched_presence = false;
    else if (f == "--max-exhaustive-set")
      cfg.match.max_exhaustive_set = static_cast<std::uint32_t>(std::stoul(match_flags[++i]));
    else if (f == "--drift-credit") cfg.match.drift_credit = true;
    else if (f == "--labels") cfg.match.label_rule = parse_label_rule(match_flags[++i]);
    else if (f == "--bin-weight") cfg.match.bin_weight = std::stod(match_flags[++i]);
    else if (f == "-w") cfg.match.w = std::stod(match_flags[++i]);
    else if (f == "--drift-reach") cfg.match.drift_reach = std::stod(match_flags[++i]);
    else if (f == "--no-drift-credit") cfg.match.drift_credit = false;
    else if (f == "--drift-wide-from")
      cfg.match.drift_wide_from = static_cast<std::uint32_t>(std::stoul(match_flags[++i]));
    else if (f == "--drift-either-edge") cfg.match.drift_either_edge = true;
    else if (f == "--unpack-removed") cfg.match.unpack_removed = true;
    else throw InputError("unknown flag " + f);
  }
  if (!cache.empty()) fs::create_directories(cache);

  const ArticulatedCollection col = make_articulated_collection(ao);
  const std::size_t classes = col.rest_meshes.size(), shapes = col.shapes.size();
  std::vector<Mrg> mrgs(classes + shapes);
  tbb::parallel_for(std::size_t{0}, mrgs.size(), [&](std::size_t i) {
    const bool rest = i < classes;
    const ArticulatedShape* sh = rest ? nullptr : &col.shapes[i - classes];
    const std::string name = fmt::format("{}-{}-{}.tmrg", ao.seed, rest ? col.class_names[i] : sh->class_name,
                                         rest ? std::string("r") : std::to_string(sh->pose));
    if (!cache.empty() && fs::exists(cache / name)) {
      mrgs[i] = load_mrg(cache / name);
      return;
    }
    mrgs[i] = build_mrg_from_mesh(rest ? col.rest_meshes[i] : sh->mesh, cfg.pipeline).mrg;
    if (!cache.empty()) save_mrg(cache / name, mrgs[i], false);
  });

  const std::uint32_t rnum = cfg.pipeline.rnum;
  const double unit = 1.0 / rnum;
  std::vector<double> all_sims;
  std::vector<Loss> total(rnum);
  unsigned fail_sim = 0, fail_level = 0, fail_any = 0;
  double cross_max = 0, own_min = 1;
  for (std::size_t k = 0; k < shapes; ++k) {
    const ArticulatedShape& sh = col.shapes[k];
    const std::size_t c = sh.group.index();
    const MatchResult res = match(mrgs[c], mrgs[classes + k], cfg.match);
    if (sh.class_name == dump_class && static_cast<int>(sh.pose) == dump_pose)
      dump(mrgs[c], mrgs[classes + k], res, dump_from);
    std::vector<double> level_sim(rnum, 0.0);
    std::vector<Loss> loss(rnum);
    account(mrgs[c], mrgs[classes + k], res, cfg.match.w, level_sim, loss);
    double worst = 1;
    for (std::uint32_t l = 0; l < rnum; ++l) worst = std::min(worst, level_sim[l] / unit);
    const bool bad_sim = res.similarity < 0.95, bad_level = worst < 0.9;
    fail_sim += bad_sim;
    fail_level += bad_level;
    fail_any += bad_sim || bad_level;
    own_min = std::min(own_min, res.similarity);
    all_sims.push_back(res.similarity);
    for (std::uint32_t l = 0; l < rnum; ++l) {
      total[l].pair += loss[l].pair;
      total[l].bins += loss[l].bins;
      total[l].l_part += loss[l].l_part;
      total[l].orphan += loss[l].orphan;
      total[l].no_range += loss[l].no_range;
      total[l].taken += loss[l].taken;
    }
    if (list || bad_sim || bad_level) {
      fmt::print("{:<10} pose {:>2}  SIM {:.4f}{}  level share", sh.class_name, sh.pose, res.similarity,
                 bad_sim || bad_level ? " FAIL" : "     ");
      for (std::uint32_t l = 0; l < rnum; ++l) fmt::print(" {:.3f}", level_sim[l] / unit);
      fmt::print("\n");
      if (bad_sim || bad_level)
        for (std::uint32_t l = 0; l < rnum; ++l)
          if (level_sim[l] / unit < 0.95)
            fmt::print(
                "    level {}: loss {:.3f} of 1/rnum = pair {:.3f} (bins {:.3f}) + orphan {:.3f} + no range "
                "{:.3f} + taken {:.3f}\n",
                l, 1 - level_sim[l] / unit, loss[l].pair / unit, loss[l].bins / unit, loss[l].orphan / unit,
                loss[l].no_range / unit, loss[l].taken / unit);
    }
  }
  // A figure against the poses of other characters (rest of c vs every other class's poses).
  for (std::size_t c = 0; c < classes; ++c)
    for (std::size_t k = 0; k < shapes; ++k)
      if (col.shapes[k].group.index() != c)
        cross_max = std::max(cross_max, match(mrgs[c], mrgs[classes + k], cfg.match).similarity);
  std::sort(all_sims.begin(), all_sims.end());
  fmt::print(
      "seed {}, {} poses x {} characters: SIM median {:.4f} min {:.4f}; SIM < 0.95: {}, a level < 90 %: {}, "
      "either: {}; max SIM to another character {:.4f}\n",
      ao.seed, ao.poses_per_class, classes, all_sims[all_sims.size() / 2], own_min, fail_sim, fail_level, fail_any,
      cross_max);
  fmt::print("mean loss per level (share of 1/rnum): pair (bins, length) / orphan / no range / taken\n");
  for (std::uint32_t l = 0; l < rnum; ++l) {
    const double n = static_cast<double>(shapes) * unit;
    fmt::print("  level {}: {:.4f} ({:.4f}, {:.4f}) / {:.4f} / {:.4f} / {:.4f}\n", l, total[l].pair / n,
               total[l].bins / n, total[l].l_part / n, total[l].orphan / n, total[l].no_range / n, total[l].taken / n);
  }
  return 0;
} catch (const std::exception& e) {
  fmt::print(stderr, "bench_poses: {}\n", e.what());
  return 1;
}
