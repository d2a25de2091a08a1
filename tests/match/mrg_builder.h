#pragma once
// Hand-built and random MRGs for the match tests (and bench_match's fallback):
// the caller gives the finest-level Reeb graph, the builder coarsens it
// exactly as Property 3 and section 4.2 say (connected children within a
// coarse range unify, coarse and cross-level R-edges are the images of the
// finer edges across coarse boundaries) and checks the result with
// validate_mrg. Header-only so that bench/ can include it.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include "reeb/mrg.h"

namespace topomatch::testing {

struct FineNode {
  std::uint32_t range = 0;  ///< finest range, 0 .. 2^(rnum-1) - 1
  double a = 1;             ///< relative area, normalised by the builder
  double l = 1;             ///< relative length, normalised by the builder
};

struct FineGraph {
  std::uint32_t rnum = 3;
  std::vector<FineNode> nodes;
  /// Undirected finest R-edges between nodes of adjacent ranges (either order).
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  /// Fill part data: finest node k gets triangles {3k, 3k+1, 3k+2}.
  bool parts = false;
};

struct BuiltMrg {
  Mrg mrg;
  /// NodeId of each FineGraph node, and of its ancestor at every level:
  /// ancestor[level][fine index].
  std::vector<std::vector<NodeId>> ancestor;
  NodeId fine(std::uint32_t k) const { return ancestor.back()[k]; }
  NodeId at(std::uint32_t level, std::uint32_t k) const { return ancestor[level][k]; }
};

inline BuiltMrg build_mrg_from_fine(const FineGraph& g) {
  const std::uint32_t rnum = g.rnum;
  const std::uint32_t n = static_cast<std::uint32_t>(g.nodes.size());
  // Per level: nodes as (range, smallest fine index), membership of fine nodes.
  struct LevelNode {
    std::uint32_t range, first;
    double a = 0, l = 0, mu_min = 2, mu_max = -1;
  };
  std::vector<std::vector<LevelNode>> levels(rnum);
  std::vector<std::vector<std::uint32_t>> member(rnum, std::vector<std::uint32_t>(n));
  double sa = 0, sl = 0;
  for (const auto& f : g.nodes) sa += f.a, sl += f.l;
  const double K = std::ldexp(1.0, static_cast<int>(rnum) - 1);
  for (std::uint32_t k = 0; k < n; ++k) {
    const auto& f = g.nodes[k];
    LevelNode ln{f.range, k};
    ln.a = f.a / sa / rnum;
    ln.l = f.l / sl / rnum;
    ln.mu_min = (f.range + 0.25) / K;
    ln.mu_max = (f.range + 0.75) / K;
    levels[rnum - 1].push_back(ln);
    member[rnum - 1][k] = k;
  }
  // Level L-1 from level L: union fine nodes joined by an edge inside a coarse range.
  for (std::uint32_t L = rnum - 1; L >= 1; --L) {
    std::vector<std::uint32_t> link(levels[L].size());
    std::iota(link.begin(), link.end(), 0u);
    auto find = [&](std::uint32_t x) {
      while (link[x] != x) x = link[x] = link[link[x]];
      return x;
    };
    for (auto [u, v] : g.edges) {
      std::uint32_t x = member[L][u], y = member[L][v];
      const std::uint32_t rx = levels[L][x].range, ry = levels[L][y].range;
      if (rx / 2 == ry / 2 && rx != ry) link[std::max(find(x), find(y))] = std::min(find(x), find(y));
    }
    std::vector<std::uint32_t> coarse_of(levels[L].size(), 0xffffffffu);
    for (std::uint32_t x = 0; x < levels[L].size(); ++x) {
      const std::uint32_t root = find(x);
      if (coarse_of[root] == 0xffffffffu) {
        coarse_of[root] = static_cast<std::uint32_t>(levels[L - 1].size());
        levels[L - 1].push_back(LevelNode{levels[L][x].range / 2, levels[L][x].first});
      }
      LevelNode& c = levels[L - 1][coarse_of[root]];
      c.a += levels[L][x].a;
      c.l += levels[L][x].l;
      c.mu_min = std::min(c.mu_min, levels[L][x].mu_min);
      c.mu_max = std::max(c.mu_max, levels[L][x].mu_max);
      c.first = std::min(c.first, levels[L][x].first);
    }
    for (std::uint32_t k = 0; k < n; ++k) member[L - 1][k] = coarse_of[find(member[L][k])];
  }
  // Order every level by (range, smallest fine index) and assign ids.
  BuiltMrg out;
  Mrg& m = out.mrg;
  m.params.rnum = rnum;
  m.level_offsets.push_back(0);
  std::vector<std::vector<std::uint32_t>> id_of(rnum);
  for (std::uint32_t L = 0; L < rnum; ++L) {
    std::vector<std::uint32_t> order(levels[L].size());
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](std::uint32_t x, std::uint32_t y) {
      return std::pair(levels[L][x].range, levels[L][x].first) < std::pair(levels[L][y].range, levels[L][y].first);
    });
    id_of[L].resize(levels[L].size());
    for (std::uint32_t x : order) {
      id_of[L][x] = static_cast<std::uint32_t>(m.nodes.size());
      RNode r;
      r.level = L;
      r.range = levels[L][x].range;
      r.attr = {levels[L][x].a, levels[L][x].l};
      r.area = levels[L][x].a;
      r.mu_min = levels[L][x].mu_min;
      r.mu_max = levels[L][x].mu_max;
      m.nodes.push_back(r);
    }
    m.level_offsets.push_back(static_cast<std::uint32_t>(m.nodes.size()));
  }
  out.ancestor.assign(rnum, std::vector<NodeId>(n));
  for (std::uint32_t L = 0; L < rnum; ++L)
    for (std::uint32_t k = 0; k < n; ++k) out.ancestor[L][k] = NodeId(id_of[L][member[L][k]]);
  for (std::uint32_t L = 1; L < rnum; ++L)
    for (std::uint32_t k = 0; k < n; ++k) m.nodes[out.ancestor[L][k].index()].parent = out.ancestor[L - 1][k];
  // Recompute coarse sums in id order from children so equation 2 holds to the last bit.
  m.child_offsets.assign(m.nodes.size() + 1, 0);
  for (const auto& r : m.nodes)
    if (r.parent.valid()) ++m.child_offsets[r.parent.index() + 1];
  for (std::size_t i = 0; i < m.nodes.size(); ++i) m.child_offsets[i + 1] += m.child_offsets[i];
  m.children.resize(m.child_offsets.back());
  {
    std::vector<std::uint32_t> fill(m.child_offsets.begin(), m.child_offsets.end() - 1);
    for (std::uint32_t i = 0; i < m.nodes.size(); ++i)
      if (m.nodes[i].parent.valid()) m.children[fill[m.nodes[i].parent.index()]++] = NodeId(i);
  }
  for (std::uint32_t i = m.level_offsets[rnum - 1]; i-- > 0;) {
    RNode& r = m.nodes[i];
    r.attr = {};
    r.area = 0;
    for (std::uint32_t k = m.child_offsets[i]; k < m.child_offsets[i + 1]; ++k) {
      r.attr += m.node(m.children[k]).attr;
      r.area += m.node(m.children[k]).area;
    }
  }
  // Edges at every level; cross edges at coarse boundaries.
  for (std::uint32_t L = 0; L < rnum; ++L) {
    for (auto [u, v] : g.edges) {
      NodeId x = out.ancestor[L][u], y = out.ancestor[L][v];
      if (m.node(x).range > m.node(y).range) std::swap(x, y);
      if (m.node(x).range + 1 != m.node(y).range) continue;
      m.edges.push_back({x, y});
      if (L >= 1 && m.node(x).range % 2 == 1) {
        m.cross_edges.push_back({x, m.node(y).parent});
        m.cross_edges.push_back({m.node(x).parent, y});
      }
    }
  }
  auto sort_unique = [](std::vector<REdge>& e) {
    std::sort(e.begin(), e.end(),
              [](const REdge& p, const REdge& q) { return std::pair(p.lower, p.upper) < std::pair(q.lower, q.upper); });
    e.erase(std::unique(e.begin(), e.end()), e.end());
  };
  sort_unique(m.edges);
  sort_unique(m.cross_edges);
  if (g.parts) {
    const std::uint32_t finest = m.level_offsets[rnum] - m.level_offsets[rnum - 1];
    for (std::uint32_t k = 0; k <= finest; ++k) m.part_offsets.push_back(3 * k);
    for (std::uint32_t t = 0; t < 3 * finest; ++t) m.part_triangles.push_back(t);
    m.vertex_mu_n.assign(3 * finest, 0.5);
  }
  validate_mrg(m, "test MRG");
  return out;
}

struct RandomMrgOptions {
  std::uint32_t rnum = 4;
  std::uint32_t steps = 12;       ///< growth steps (about the finest node count)
  double loop_probability = 0.1;  ///< a step joins two existing nodes (a loop)
  double spread = 1.0;            ///< attributes are exp(spread * N(0, 1))
  std::uint32_t components = 1;   ///< connected components (several coarsest nodes)
};

/// A random Reeb-like finest graph: each component starts as one node in a
/// random range and grows by extending a random node to a new node in an
/// adjacent range (branches), sometimes by joining a node to an existing
/// node of an adjacent range (loops, merges).
inline FineGraph random_fine_graph(std::uint64_t seed, const RandomMrgOptions& o) {
  std::mt19937_64 rng(seed);
  FineGraph g;
  g.rnum = o.rnum;
  const std::uint32_t K = 1u << (o.rnum - 1);
  std::normal_distribution<double> normal(0, 1);
  std::uniform_real_distribution<double> unit(0, 1);
  auto attr = [&] { return std::exp(o.spread * normal(rng)); };
  std::vector<std::uint32_t> comp;
  for (std::uint32_t c = 0; c < o.components; ++c) {
    g.nodes.push_back({static_cast<std::uint32_t>(rng() % K), attr(), attr()});
    comp.push_back(c);
  }
  for (std::uint32_t s = 0; s < o.steps; ++s) {
    const std::uint32_t u = static_cast<std::uint32_t>(rng() % g.nodes.size());
    const std::uint32_t r = g.nodes[u].range;
    int dir = (rng() % 2) ? 1 : -1;
    if (K == 1) break;
    if (r == 0) dir = 1;
    if (r + 1 == K) dir = -1;
    const std::uint32_t r2 = static_cast<std::uint32_t>(static_cast<int>(r) + dir);
    if (unit(rng) < o.loop_probability) {
      std::vector<std::uint32_t> options;
      for (std::uint32_t v = 0; v < g.nodes.size(); ++v)
        if (g.nodes[v].range == r2 && comp[v] == comp[u] &&
            std::find(g.edges.begin(), g.edges.end(), std::pair(std::min(u, v), std::max(u, v))) == g.edges.end())
          options.push_back(v);
      if (!options.empty()) {
        const std::uint32_t v = options[rng() % options.size()];
        g.edges.emplace_back(std::min(u, v), std::max(u, v));
        continue;
      }
    }
    const auto v = static_cast<std::uint32_t>(g.nodes.size());
    g.nodes.push_back({r2, attr(), attr()});
    comp.push_back(comp[u]);
    g.edges.emplace_back(u, v);
  }
  return g;
}

inline Mrg random_mrg(std::uint64_t seed, const RandomMrgOptions& o) {
  return build_mrg_from_fine(random_fine_graph(seed, o)).mrg;
}

}  // namespace topomatch::testing
