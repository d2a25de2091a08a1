#pragma once
// Union-find over dense indices 0 .. n-1.

#include <cstdint>
#include <numeric>
#include <utility>
#include <vector>

namespace topomatch {

/// Disjoint sets with path halving. The smaller index becomes the root, so
/// every root (and anything derived from roots) does not depend on the order
/// of unions.
struct DisjointSets {
  std::vector<std::uint32_t> parent;

  explicit DisjointSets(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }

  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) {
      parent[x] = parent[parent[x]];
      x = parent[x];
    }
    return x;
  }

  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (a < b) std::swap(a, b);
    parent[a] = b;
  }
};

}  // namespace topomatch
