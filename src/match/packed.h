#pragma once
// A compact, exact encoding of what the matcher reads from an MRG (paper
// section 5): a search index holds one per entry and unpacks only the
// candidates its bound keeps (db/search.h, docs/retrieval.md).

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "match/prepared.h"
#include "reeb/mrg.h"

namespace topomatch {

/// The matcher's input of one MRG in a few bytes per R-node: level sizes,
/// ranges and parents as variable-length integers, R-edges as deltas, and the
/// attributes (a, l and area bins) as raw doubles. Attributes of coarser nodes
/// are left out when they equal the sum of their children's added in id order
/// (equation 2, how reeb/build.h makes them), and then recomputed by that
/// same sum, so unpack() gives the same PreparedMrg bit for bit. The packing
/// also keeps PreparedMrg::fingerprint() (8 bytes, format version 2), which
/// prepare() takes instead of hashing the content again (version 1 bytes,
/// without it, are still read and hashed). Typically
/// 20-40 bytes per R-node without area bins, against about 150 for a
/// PreparedMrg.
class PackedMrg {
public:
  PackedMrg() = default;

  /// Packs `mrg` after checking it as PreparedMrg does (throws InputError
  /// naming `what`). Part data and MeshStats are not kept.
  static PackedMrg pack(const Mrg& mrg, const std::string& what = "MRG");

  /// Takes bytes written by bytes() (e.g. stored in a database). Checks the
  /// header only; unpack() checks the rest. Throws InputError naming `what`.
  static PackedMrg from_bytes(std::span<const std::byte> bytes, const std::string& what);
  /// The same, keeping `bytes` itself (no copy: a database load reads a
  /// hundred thousand of them).
  static PackedMrg from_bytes(std::vector<std::byte>&& bytes, const std::string& what);

  bool empty() const { return bytes_.empty(); }
  /// rnum of the packed MRG (0 when empty).
  std::uint32_t rnum() const { return empty() ? 0 : std::to_integer<std::uint32_t>(bytes_[1]); }
  std::span<const std::byte> bytes() const { return bytes_; }
  /// Heap bytes held.
  std::size_t memory() const { return bytes_.capacity(); }

  /// The MRG again, with what the matcher reads (levels, ranges, parents,
  /// attributes, area bins, R-edges; no part data, no MeshStats, no mu or
  /// area). Every count and index is checked: throws InputError naming
  /// `what` on damaged bytes. `out` is reused (its buffers keep their capacity).
  void unpack(Mrg& out, const std::string& what = "MRG") const;
  /// PreparedMrg(unpack()): the same matcher view as PreparedMrg of the
  /// packed MRG. Same throws.
  PreparedMrg prepare(const std::string& what = "MRG") const;
  /// The same into `out`, reusing its buffers: what a search does for each
  /// candidate it compares. Reads the bytes straight into the view (no Mrg in
  /// between), with the same values and checks as PreparedMrg::assign of
  /// unpack(). Same throws.
  void prepare(PreparedMrg& out, const std::string& what = "MRG") const;

private:
  // unpack(); returns true with *fingerprint set when the bytes hold one.
  bool unpack_with_fingerprint(Mrg& out, const std::string& what, std::uint64_t* fingerprint) const;

  std::vector<std::byte> bytes_;
};

}  // namespace topomatch
