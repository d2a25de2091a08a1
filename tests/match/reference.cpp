#include "match/reference.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <vector>

namespace topomatch::testing {

namespace {

// Same-level neighbours of every node, from Mrg::edges directly.
std::vector<std::vector<std::uint32_t>> neighbours(const Mrg& g) {
  std::vector<std::vector<std::uint32_t>> nb(g.nodes.size());
  for (const REdge& e : g.edges) {
    nb[e.lower.value].push_back(e.upper.value);
    nb[e.upper.value].push_back(e.lower.value);
  }
  return nb;
}

// Nodes joined to `seeds` by a same-level path of strictly increasing ranges
// or of strictly decreasing ranges (the seeds themselves excluded).
std::set<std::uint32_t> monotone_reach(const Mrg& g, const std::vector<std::vector<std::uint32_t>>& nb,
                                       const std::vector<std::uint32_t>& seeds) {
  std::set<std::uint32_t> out;
  for (int step : {+1, -1}) {
    std::function<void(std::uint32_t)> walk = [&](std::uint32_t x) {
      for (std::uint32_t y : nb[x]) {
        if (static_cast<int>(g.nodes[y].range) != static_cast<int>(g.nodes[x].range) + step) continue;
        if (out.insert(y).second) walk(y);
      }
    };
    for (std::uint32_t s : seeds) walk(s);
  }
  for (std::uint32_t s : seeds) out.erase(s);
  return out;
}

bool share_neighbour(const std::vector<std::vector<std::uint32_t>>& nb, const std::vector<std::uint32_t>& members) {
  std::set<std::uint32_t> common(nb[members[0]].begin(), nb[members[0]].end());
  for (std::size_t k = 1; k < members.size(); ++k) {
    std::set<std::uint32_t> next;
    for (std::uint32_t y : nb[members[k]])
      if (common.count(y)) next.insert(y);
    common = std::move(next);
  }
  return !common.empty();
}

double sim_of(const Mrg& r, const std::vector<std::uint32_t>& rn, const Mrg& s, const std::vector<std::uint32_t>& sn,
              double w) {
  double ar = 0, lr = 0, as = 0, ls = 0;
  for (auto x : rn) ar += r.nodes[x].attr.a, lr += r.nodes[x].attr.l;
  for (auto x : sn) as += s.nodes[x].attr.a, ls += s.nodes[x].attr.l;
  return w * std::min(ar, as) + (1 - w) * std::min(lr, ls);
}

std::vector<std::uint32_t> ids(const std::vector<NodeId>& v) {
  std::vector<std::uint32_t> out;
  for (NodeId x : v) out.push_back(x.value);
  return out;
}

}  // namespace

std::string check_match(const Mrg& r, const Mrg& s, const MatchResult& result, double w) {
  const Mrg* g[2] = {&r, &s};
  const auto nb_r = neighbours(r), nb_s = neighbours(s);
  const std::vector<std::vector<std::uint32_t>>* nb[2] = {&nb_r, &nb_s};
  std::vector<std::vector<std::size_t>> mlist[2] = {std::vector<std::vector<std::size_t>>(r.nodes.size()),
                                                    std::vector<std::vector<std::size_t>>(s.nodes.size())};
  std::vector<long> pair_of[2] = {std::vector<long>(r.nodes.size(), -1), std::vector<long>(s.nodes.size(), -1)};
  double total = 0;
  std::ostringstream err;
  for (std::size_t k = 0; k < result.pairs.size(); ++k) {
    const MatchedPair& p = result.pairs[k];
    const std::vector<std::uint32_t> nodes[2] = {ids(p.r_nodes), ids(p.s_nodes)};
    if (nodes[0].empty() || nodes[1].empty()) return "pair " + std::to_string(k) + " has an empty side";
    if (nodes[0].size() > 1 && nodes[1].size() > 1) return "pair " + std::to_string(k) + " is many-to-many";
    std::uint32_t range = 0;
    bool first = true;
    for (int t = 0; t < 2; ++t) {
      for (std::uint32_t x : nodes[t]) {
        if (x >= g[t]->nodes.size()) return "pair " + std::to_string(k) + " names a node out of range";
        if (pair_of[t][x] >= 0) return "pair " + std::to_string(k) + " reuses a matched node";
        const RNode& node = g[t]->nodes[x];
        if (node.level != p.level) return "pair " + std::to_string(k) + " mixes levels";
        if (first) range = node.range, first = false;
        if (node.range != range) return "pair " + std::to_string(k) + " mixes mu_n-ranges (rule 1)";
      }
    }
    if (p.level > 0) {
      const long parent_pair = pair_of[0][r.nodes[nodes[0][0]].parent.value];
      if (parent_pair < 0) return "pair " + std::to_string(k) + ": parent not matched (rule 1)";
      for (int t = 0; t < 2; ++t)
        for (std::uint32_t x : nodes[t])
          if (pair_of[t][g[t]->nodes[x].parent.value] != parent_pair)
            return "pair " + std::to_string(k) + ": parents not matched to each other (rule 1)";
    }
    const auto& reference = mlist[0][nodes[0][0]];
    for (int t = 0; t < 2; ++t)
      for (std::uint32_t x : nodes[t])
        if (mlist[t][x] != reference) return "pair " + std::to_string(k) + ": MLISTs differ (rule 2)";
    for (int t = 0; t < 2; ++t)
      if (nodes[t].size() > 1 && !share_neighbour(*nb[t], nodes[t]))
        return "pair " + std::to_string(k) + ": set without a common neighbour (5.5)";
    const double sim = sim_of(r, nodes[0], s, nodes[1], w);
    if (std::abs(sim - p.sim) > 1e-15) return "pair " + std::to_string(k) + ": wrong sim";
    total += sim;
    for (int t = 0; t < 2; ++t) {
      for (std::uint32_t x : nodes[t]) pair_of[t][x] = static_cast<long>(k);
      for (std::uint32_t y : monotone_reach(*g[t], *nb[t], nodes[t])) mlist[t][y].push_back(k);
    }
  }
  if (std::abs(std::min(total, 1.0) - result.similarity) > 1e-12)
    return "SIM " + std::to_string(result.similarity) + " is not the sum of pair sims " + std::to_string(total);
  return {};
}

std::optional<double> best_consistent_sim(const Mrg& r, const Mrg& s, double w, std::size_t max_states) {
  const Mrg* g[2] = {&r, &s};
  const auto nb_r = neighbours(r), nb_s = neighbours(s);
  const std::vector<std::vector<std::uint32_t>>* nb[2] = {&nb_r, &nb_s};

  // Every potential pair: same level and range, one node on one side and a
  // single node or a set with a common neighbour on the other.
  struct Potential {
    std::vector<std::uint32_t> nodes[2];
    std::set<std::uint32_t> reach[2];
    double sim;
  };
  std::vector<Potential> all;
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::uint32_t>> by_range[2];
  for (int t = 0; t < 2; ++t)
    for (std::uint32_t i = 0; i < g[t]->nodes.size(); ++i)
      by_range[t][{g[t]->nodes[i].level, g[t]->nodes[i].range}].push_back(i);
  auto add = [&](const std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& b) {
    Potential p;
    p.nodes[0] = a;
    p.nodes[1] = b;
    for (int t = 0; t < 2; ++t) p.reach[t] = monotone_reach(*g[t], *nb[t], p.nodes[t]);
    p.sim = sim_of(r, a, s, b, w);
    all.push_back(std::move(p));
  };
  for (const auto& [key, rs] : by_range[0]) {
    auto it = by_range[1].find(key);
    if (it == by_range[1].end()) continue;
    const auto& ss = it->second;
    for (auto x : rs)
      for (auto y : ss) add({x}, {y});
    for (int t = 0; t < 2; ++t) {
      const auto& many = t == 0 ? rs : ss;
      const auto& one = t == 0 ? ss : rs;
      if (many.size() > 20) return std::nullopt;
      for (std::uint32_t mask = 1; mask < (1u << many.size()); ++mask) {
        std::vector<std::uint32_t> set;
        for (std::size_t j = 0; j < many.size(); ++j)
          if (mask & (1u << j)) set.push_back(many[j]);
        if (set.size() < 2 || !share_neighbour(*nb[t], set)) continue;
        for (auto y : one) t == 0 ? add(set, {y}) : add({y}, set);
      }
    }
  }

  std::vector<long> pair_of[2] = {std::vector<long>(r.nodes.size(), -1), std::vector<long>(s.nodes.size(), -1)};
  std::vector<std::size_t> chosen;  // indices into `all`, in the order added
  std::set<std::vector<std::size_t>> seen;
  double best = 0;
  bool overflow = false;

  auto admissible = [&](const Potential& p) {
    for (int t = 0; t < 2; ++t)
      for (auto x : p.nodes[t])
        if (pair_of[t][x] >= 0) return false;
    const RNode& first = r.nodes[p.nodes[0][0]];
    if (first.level > 0) {
      const long parent = pair_of[0][first.parent.value];
      if (parent < 0) return false;
      for (int t = 0; t < 2; ++t)
        for (auto x : p.nodes[t])
          if (pair_of[t][g[t]->nodes[x].parent.value] != parent) return false;
    }
    // MLIST of a node = the chosen pairs whose reach holds it.
    for (std::size_t q : chosen) {
      const bool in = all[q].reach[0].count(p.nodes[0][0]) > 0;
      for (int t = 0; t < 2; ++t)
        for (auto x : p.nodes[t])
          if ((all[q].reach[t].count(x) > 0) != in) return false;
    }
    return true;
  };

  std::function<void(double)> dfs = [&](double sum) {
    if (overflow) return;
    std::vector<std::size_t> key = chosen;
    std::sort(key.begin(), key.end());
    if (!seen.insert(key).second) return;
    if (seen.size() > max_states) {
      overflow = true;
      return;
    }
    best = std::max(best, sum);
    for (std::size_t i = 0; i < all.size(); ++i) {
      if (!admissible(all[i])) continue;
      chosen.push_back(i);
      for (int t = 0; t < 2; ++t)
        for (auto x : all[i].nodes[t]) pair_of[t][x] = static_cast<long>(i);
      dfs(sum + all[i].sim);
      for (int t = 0; t < 2; ++t)
        for (auto x : all[i].nodes[t]) pair_of[t][x] = -1;
      chosen.pop_back();
    }
  };
  dfs(0);
  if (overflow) return std::nullopt;
  return std::min(best, 1.0);
}

}  // namespace topomatch::testing
