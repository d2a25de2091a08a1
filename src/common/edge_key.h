#pragma once
// The key of an undirected edge between two vertex indices, for hashing and
// sorting edges: (min << 32) | max, so that (a, b) and (b, a) share it.

#include <cstdint>
#include <utility>

namespace topomatch {

using EdgeKey = std::uint64_t;

constexpr EdgeKey edge_key(std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  return (EdgeKey{a} << 32) | b;
}

/// The smaller and the larger vertex of an edge key.
constexpr std::uint32_t edge_key_first(EdgeKey key) { return static_cast<std::uint32_t>(key >> 32); }
constexpr std::uint32_t edge_key_second(EdgeKey key) { return static_cast<std::uint32_t>(key & 0xffffffffu); }

}  // namespace topomatch
