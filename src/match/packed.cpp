#include "match/packed.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <tuple>
#include <utility>

#include <fmt/format.h>

#include "common/error.h"

namespace topomatch {

namespace {

// Layout: u8 version, u8 rnum, u8 bin count, u8 flags; from version 2 the
// u64 PreparedMrg::fingerprint() (little endian); varint node count of
// each level; varint range of each node; varint (parent - start of the
// parent's level) of each node below level 0; varint same-level edge count,
// then per edge (sorted by lower, upper) the step (lower - previous lower)
// and the code zigzag (upper - lower) (Writer::step_and_code); cross-level
// edges as write_cross_edges says; then the doubles a,
// l and the bins of each stored node (all nodes, or the finest level only
// with k_derived).
constexpr std::uint8_t k_version = 2;              // written
constexpr std::uint8_t k_first_fingerprinted = 2;  // versions from this one keep the fingerprint
constexpr std::uint8_t k_derived = 1;              // coarser attributes are the sums of their children's

std::uint64_t zigzag(std::int64_t v) {
  return (static_cast<std::uint64_t>(v) << 1) ^ static_cast<std::uint64_t>(v >> 63);
}
std::int64_t unzigzag(std::uint64_t v) { return static_cast<std::int64_t>(v >> 1) ^ -static_cast<std::int64_t>(v & 1); }

class Writer {
public:
  // An edge in usually one byte: (code << 2) | min(step, 3), then step - 3 if step >= 3.
  void step_and_code(std::uint64_t step, std::uint64_t code) {
    varint((code << 2) | std::min<std::uint64_t>(step, 3));
    if (step >= 3) varint(step - 3);
  }
  void u8(std::uint8_t v) { out.push_back(std::byte{v}); }
  void varint(std::uint64_t v) {
    while (v >= 0x80) {
      u8(static_cast<std::uint8_t>(v | 0x80));
      v >>= 7;
    }
    u8(static_cast<std::uint8_t>(v));
  }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
  void u64(std::uint64_t bits) {
    for (int k = 0; k < 8; ++k) u8(static_cast<std::uint8_t>(bits >> (8 * k)));
  }
  std::vector<std::byte> out;
};

class Reader {
public:
  Reader(std::span<const std::byte> bytes, const std::string& what) : bytes_(bytes), what_(what) {}
  [[noreturn]] void fail(const std::string& reason) const {
    throw InputError(fmt::format("{}: packed MRG: {}", what_, reason));
  }
  std::uint8_t u8() {
    if (pos_ >= bytes_.size()) fail("truncated");
    return std::to_integer<std::uint8_t>(bytes_[pos_++]);
  }
  std::uint64_t varint() {
    std::uint64_t v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      const std::uint8_t b = u8();
      v |= std::uint64_t{b & 0x7fu} << shift;
      if (!(b & 0x80)) return v;
    }
    fail("a variable-length integer is too long");
  }
  std::uint32_t u32_below(std::uint64_t limit, const char* name) {
    const std::uint64_t v = varint();
    if (v >= limit) fail(fmt::format("{} {} out of range (limit {})", name, v, limit));
    return static_cast<std::uint32_t>(v);
  }
  std::pair<std::uint64_t, std::uint64_t> step_and_code() {
    const std::uint64_t v = varint();
    std::uint64_t step = v & 3;
    if (step == 3) {
      const std::uint64_t more = varint();
      if (more > (std::uint64_t{1} << 32)) fail("an R-edge step is out of range");
      step += more;
    }
    return {step, v >> 2};
  }
  double f64() { return std::bit_cast<double>(u64()); }
  std::uint64_t u64() {
    if (bytes_.size() - pos_ < 8) fail("truncated");
    std::uint64_t bits = 0;
    for (int k = 0; k < 8; ++k) bits |= std::uint64_t{std::to_integer<std::uint8_t>(bytes_[pos_ + k])} << (8 * k);
    pos_ += 8;
    return bits;
  }
  std::size_t left() const { return bytes_.size() - pos_; }

private:
  std::span<const std::byte> bytes_;
  std::size_t pos_ = 0;
  const std::string& what_;
};

// Node i's attribute and bins folded from its children in id order, as
// reeb/build.h and reeb/area_bins.h make them.
struct Folded {
  std::vector<Attribute> attr;
  std::vector<double> bins;
};

Folded fold_children(const Mrg& mrg) {
  const std::size_t n = mrg.nodes.size(), nb = mrg.params.area_bins;
  Folded f{std::vector<Attribute>(n), std::vector<double>(n * nb, 0.0)};
  const std::uint32_t finest = mrg.params.rnum - 1;
  for (std::uint32_t i = mrg.level_offsets[finest]; i < n; ++i) {
    f.attr[i] = mrg.nodes[i].attr;
    for (std::size_t b = 0; b < nb; ++b) f.bins[i * nb + b] = mrg.area_bins[i * nb + b];
  }
  // Finest to coarsest, children of one parent in increasing id order.
  for (std::uint32_t level = finest; level > 0; --level)
    for (std::uint32_t i = mrg.level_offsets[level]; i < mrg.level_offsets[level + 1]; ++i) {
      const std::size_t p = mrg.nodes[i].parent.index();
      f.attr[p] += f.attr[i];
      for (std::size_t b = 0; b < nb; ++b) f.bins[p * nb + b] += f.bins[i * nb + b];
    }
  return f;
}

bool same_bits(double x, double y) { return std::bit_cast<std::uint64_t>(x) == std::bit_cast<std::uint64_t>(y); }

bool coarse_attributes_derived(const Mrg& mrg) {
  const Folded f = fold_children(mrg);
  const std::size_t nb = mrg.params.area_bins;
  for (std::size_t i = 0; i < mrg.level_offsets[mrg.params.rnum - 1]; ++i) {
    if (!same_bits(f.attr[i].a, mrg.nodes[i].attr.a) || !same_bits(f.attr[i].l, mrg.nodes[i].attr.l)) return false;
    for (std::size_t b = 0; b < nb; ++b)
      if (!same_bits(f.bins[i * nb + b], mrg.area_bins[i * nb + b])) return false;
  }
  return true;
}

void write_edges(Writer& w, std::vector<REdge> edges) {
  std::sort(edges.begin(), edges.end(), [](const REdge& x, const REdge& y) {
    return std::tie(x.lower.value, x.upper.value) < std::tie(y.lower.value, y.upper.value);
  });
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  w.varint(edges.size());
  std::uint32_t previous = 0;
  for (const REdge& e : edges) {
    w.step_and_code(e.lower.value - previous, zigzag(std::int64_t{e.upper.value} - std::int64_t{e.lower.value}));
    previous = e.lower.value;
  }
}

void read_edges(Reader& r, std::uint32_t n, std::vector<REdge>& edges) {
  // Each edge takes at least two bytes: a count beyond that is damage, not an allocation.
  const std::uint64_t count = r.varint();
  if (count > r.left() / 2) r.fail(fmt::format("{} R-edges in {} bytes", count, r.left()));
  edges.resize(count);
  std::uint64_t lower = 0;
  for (REdge& e : edges) {
    const auto [step, code] = r.step_and_code();
    lower += step;
    if (lower >= n) r.fail("an R-edge end is out of range");
    const std::int64_t upper = static_cast<std::int64_t>(lower) + unzigzag(code);
    if (upper < 0 || upper >= n) r.fail("an R-edge end is out of range");
    e.lower = NodeId(static_cast<std::uint32_t>(lower));
    e.upper = NodeId(static_cast<std::uint32_t>(upper));
  }
}

// Cross-level edges by their finer end: the step (finer - previous finer)
// and the code zigzag (coarser - parent of finer) times 2 plus 1 when the
// finer end is the lower one: the coarser end is next to the finer end's
// parent, so both numbers are small.
void write_cross_edges(Writer& w, const Mrg& mrg) {
  struct Cross {
    std::uint32_t finer, coarser, finer_lower;
    auto key() const { return std::tie(finer, coarser, finer_lower); }
  };
  std::vector<Cross> edges;
  for (const REdge& e : mrg.cross_edges) {
    const bool lower_finer = mrg.nodes[e.lower.value].level > mrg.nodes[e.upper.value].level;
    edges.push_back(lower_finer ? Cross{e.lower.value, e.upper.value, 1} : Cross{e.upper.value, e.lower.value, 0});
  }
  std::sort(edges.begin(), edges.end(), [](const Cross& x, const Cross& y) { return x.key() < y.key(); });
  edges.erase(
      std::unique(edges.begin(), edges.end(), [](const Cross& x, const Cross& y) { return x.key() == y.key(); }),
      edges.end());
  w.varint(edges.size());
  std::uint32_t previous = 0;
  for (const Cross& e : edges) {
    const std::int64_t delta = std::int64_t{e.coarser} - std::int64_t{mrg.nodes[e.finer].parent.value};
    w.step_and_code(e.finer - previous, zigzag(delta) * 2 + e.finer_lower);
    previous = e.finer;
  }
}

// level(i) and parent(i) of the nodes read so far (the finer end's parent
// places the coarser end).
template <class Level, class Parent>
void read_cross_edges(Reader& r, std::uint32_t n, const Level& level, const Parent& parent, std::vector<REdge>& edges) {
  const std::uint64_t count = r.varint();
  if (count > r.left() / 2) r.fail(fmt::format("{} cross-level R-edges in {} bytes", count, r.left()));
  edges.resize(count);
  std::uint64_t finer = 0;
  for (REdge& e : edges) {
    const auto [step, code] = r.step_and_code();
    finer += step;
    if (finer >= n || level(finer) == 0) r.fail("a cross-level R-edge has an invalid finer end");
    const std::int64_t delta = unzigzag(code >> 1);
    const std::int64_t coarser = std::int64_t{parent(finer)} + delta;
    if (coarser < 0 || coarser >= n) r.fail("a cross-level R-edge has an invalid coarser end");
    const NodeId f(static_cast<std::uint32_t>(finer)), c(static_cast<std::uint32_t>(coarser));
    e = (code & 1) ? REdge{f, c} : REdge{c, f};
  }
}

// The header: version, rnum, bin count, flags, fingerprint (from version 2).
struct Header {
  std::uint32_t rnum = 0, bins = 0;
  bool derived = false, fingerprinted = false;
  std::uint64_t fingerprint = 0;
};

Header read_header(Reader& r) {
  Header h;
  const std::uint8_t version = r.u8();
  if (version < 1 || version > k_version) r.fail("unknown version");
  h.rnum = r.u8();
  h.bins = r.u8();
  h.derived = (r.u8() & k_derived) != 0;
  if (h.rnum < 1 || h.rnum > max_rnum || h.bins > max_area_bins) r.fail("bad header");
  h.fingerprinted = version >= k_first_fingerprinted;
  if (h.fingerprinted) h.fingerprint = r.u64();
  return h;
}

// Level offsets from the level sizes: `offsets` gets rnum + 1 values.
void read_level_offsets(Reader& r, std::uint32_t rnum, std::vector<std::uint32_t>& offsets) {
  offsets.assign(1, 0);
  for (std::uint32_t l = 0; l < rnum; ++l) {
    // Every node takes at least one byte (its range): larger counts are damage.
    const std::uint64_t count = r.varint();
    if (count > r.left()) r.fail(fmt::format("{} R-nodes at level {} in {} bytes", count, l, r.left()));
    offsets.push_back(offsets.back() + static_cast<std::uint32_t>(count));
    if (offsets.back() < count) r.fail("too many R-nodes");
  }
}

}  // namespace

PackedMrg PackedMrg::pack(const Mrg& mrg, const std::string& what) {
  const PreparedMrg checked(mrg, what);  // every index the packing reads is valid after this
  const std::uint32_t rnum = mrg.params.rnum, nb = mrg.params.area_bins;
  const bool derived = coarse_attributes_derived(mrg);
  Writer w;
  w.u8(k_version);
  w.u8(static_cast<std::uint8_t>(rnum));
  w.u8(static_cast<std::uint8_t>(nb));
  w.u8(derived ? k_derived : 0);
  w.u64(checked.fingerprint());
  for (std::uint32_t l = 0; l < rnum; ++l) w.varint(mrg.level_offsets[l + 1] - mrg.level_offsets[l]);
  for (const RNode& node : mrg.nodes) w.varint(node.range);
  for (const RNode& node : mrg.nodes)
    if (node.level > 0) w.varint(node.parent.value - mrg.level_offsets[node.level - 1]);
  write_edges(w, mrg.edges);
  write_cross_edges(w, mrg);
  const std::size_t first = derived ? mrg.level_offsets[rnum - 1] : 0;
  for (std::size_t i = first; i < mrg.nodes.size(); ++i) {
    w.f64(mrg.nodes[i].attr.a);
    w.f64(mrg.nodes[i].attr.l);
    for (std::size_t b = 0; b < nb; ++b) w.f64(mrg.area_bins[i * nb + b]);
  }
  PackedMrg p;
  w.out.shrink_to_fit();
  p.bytes_ = std::move(w.out);
  return p;
}

PackedMrg PackedMrg::from_bytes(std::span<const std::byte> bytes, const std::string& what) {
  return from_bytes(std::vector<std::byte>(bytes.begin(), bytes.end()), what);
}

PackedMrg PackedMrg::from_bytes(std::vector<std::byte>&& bytes, const std::string& what) {
  Reader r(bytes, what);
  if (const std::uint8_t v = r.u8(); v < 1 || v > k_version)
    r.fail(fmt::format("version {} (this topomatch reads 1 to {})", v, k_version));
  if (const std::uint8_t rnum = r.u8(); rnum < 1 || rnum > max_rnum)
    r.fail(fmt::format("rnum {} outside [1, {}]", rnum, max_rnum));
  if (const std::uint8_t nb = r.u8(); nb > max_area_bins) r.fail(fmt::format("{} area bins", nb));
  PackedMrg p;
  p.bytes_ = std::move(bytes);
  return p;
}

void PackedMrg::unpack(Mrg& out, const std::string& what) const {
  std::uint64_t fingerprint = 0;
  unpack_with_fingerprint(out, what, &fingerprint);
}

bool PackedMrg::unpack_with_fingerprint(Mrg& out, const std::string& what, std::uint64_t* fingerprint) const {
  Reader r(bytes_, what);
  const Header h = read_header(r);
  const std::uint32_t rnum = h.rnum, nb = h.bins;
  const bool derived = h.derived;
  if (h.fingerprinted) *fingerprint = h.fingerprint;
  out.params = MrgParams{};
  out.params.rnum = rnum;
  out.params.area_bins = nb;
  read_level_offsets(r, rnum, out.level_offsets);
  const std::uint32_t n = out.level_offsets.back();
  out.nodes.assign(n, RNode{});
  for (std::uint32_t l = 0; l < rnum; ++l)
    for (std::uint32_t i = out.level_offsets[l]; i < out.level_offsets[l + 1]; ++i) {
      out.nodes[i].level = l;
      out.nodes[i].range = r.u32_below(std::uint64_t{1} << l, "range");
    }
  for (std::uint32_t l = 1; l < rnum; ++l)
    for (std::uint32_t i = out.level_offsets[l]; i < out.level_offsets[l + 1]; ++i)
      out.nodes[i].parent =
          NodeId(out.level_offsets[l - 1] + r.u32_below(out.level_offsets[l] - out.level_offsets[l - 1], "parent"));
  read_edges(r, n, out.edges);
  read_cross_edges(
      r, n, [&](std::uint64_t i) { return out.nodes[i].level; },
      [&](std::uint64_t i) { return out.nodes[i].parent.value; }, out.cross_edges);
  const std::uint32_t first = derived ? out.level_offsets[rnum - 1] : 0;
  if (r.left() != std::size_t{n - first} * 8 * (2 + nb)) r.fail("the attributes do not match the R-node count");
  out.area_bins.assign(std::size_t{n} * nb, 0.0);
  for (std::uint32_t i = first; i < n; ++i) {
    out.nodes[i].attr.a = r.f64();
    out.nodes[i].attr.l = r.f64();
    for (std::size_t b = 0; b < nb; ++b) out.area_bins[i * nb + b] = r.f64();
  }
  if (derived) {
    for (std::uint32_t level = rnum - 1; level > 0; --level)
      for (std::uint32_t i = out.level_offsets[level]; i < out.level_offsets[level + 1]; ++i) {
        const std::size_t p = out.nodes[i].parent.index();
        out.nodes[p].attr += out.nodes[i].attr;
        for (std::size_t b = 0; b < nb; ++b) out.area_bins[p * nb + b] += out.area_bins[i * nb + b];
      }
  }
  out.child_offsets.clear();
  out.children.clear();
  out.vertex_mu_n.clear();
  out.part_offsets.clear();
  out.part_triangles.clear();
  return h.fingerprinted;
}

PreparedMrg PackedMrg::prepare(const std::string& what) const {
  PreparedMrg out;
  prepare(out, what);
  return out;
}

// Straight from the bytes into the view, without the Mrg in between: the
// same values in the same order as unpack() then PreparedMrg::assign (the
// coarser attributes summed as unpack() sums them), with the checks of both.
struct PackedPrepare {
  static void run(std::span<const std::byte> bytes, PreparedMrg& out, const std::string& what);
  static void read_nodes(Reader& r, PreparedMrg& out);
  static void read_attributes(Reader& r, const Header& h, PreparedMrg& out);
};

void PackedPrepare::run(std::span<const std::byte> bytes, PreparedMrg& out, const std::string& what) {
  thread_local std::vector<REdge> edges, cross_edges;
  Reader r(bytes, what);
  const Header h = read_header(r);
  out.rnum_ = h.rnum;
  read_level_offsets(r, h.rnum, out.level_offsets_);
  const std::uint32_t n = out.level_offsets_.back();
  if (n >= PreparedMrg::none) r.fail("too many R-nodes");
  read_nodes(r, out);
  read_edges(r, n, edges);
  read_cross_edges(
      r, n, [&](std::uint64_t i) { return out.level_[i]; }, [&](std::uint64_t i) { return out.parent_[i]; },
      cross_edges);
  read_attributes(r, h, out);
  out.finish(edges, cross_edges, what);
  if (h.fingerprinted) out.fingerprint_ = h.fingerprint;
  else out.compute_fingerprint();
}

// Levels, ranges and parents into `out` (its level offsets set); a parent
// must nest (its range half the node's), as PreparedMrg checks.
void PackedPrepare::read_nodes(Reader& r, PreparedMrg& out) {
  const std::vector<std::uint32_t>& off = out.level_offsets_;
  const std::uint32_t n = off.back();
  out.level_.resize(n);
  out.range_.resize(n);
  out.parent_.resize(n);
  for (std::uint32_t l = 0; l < out.rnum_; ++l)
    for (std::uint32_t i = off[l]; i < off[l + 1]; ++i) {
      out.level_[i] = l;
      out.range_[i] = r.u32_below(std::uint64_t{1} << l, "range");
    }
  for (std::uint32_t i = off[0]; i < off[1]; ++i) out.parent_[i] = PreparedMrg::none;
  for (std::uint32_t l = 1; l < out.rnum_; ++l)
    for (std::uint32_t i = off[l]; i < off[l + 1]; ++i) {
      const std::uint32_t p = off[l - 1] + r.u32_below(off[l] - off[l - 1], "parent");
      if (out.range_[p] != out.range_[i] / 2) r.fail(fmt::format("R-node {} and its parent {} do not nest", i, p));
      out.parent_[i] = p;
    }
}

// a, l and the bins of the stored nodes; with k_derived the coarser ones
// summed from their children's, finest to coarsest, in id order (as unpack()).
void PackedPrepare::read_attributes(Reader& r, const Header& h, PreparedMrg& out) {
  const std::vector<std::uint32_t>& off = out.level_offsets_;
  const std::uint32_t n = off.back(), nb = h.bins;
  const std::uint32_t first = h.derived ? off[h.rnum - 1] : 0;
  if (r.left() != std::size_t{n - first} * 8 * (2 + nb)) r.fail("the attributes do not match the R-node count");
  out.attr_.assign(n, Attribute{});
  out.bin_count_ = nb;
  out.bins_.assign(std::size_t{n} * nb, 0.0);
  for (std::uint32_t i = first; i < n; ++i) {
    out.attr_[i].a = r.f64();
    out.attr_[i].l = r.f64();
    for (std::size_t b = 0; b < nb; ++b) out.bins_[i * nb + b] = r.f64();
  }
  if (!h.derived) return;
  for (std::uint32_t level = h.rnum - 1; level > 0; --level)
    for (std::uint32_t i = off[level]; i < off[level + 1]; ++i) {
      const std::size_t p = out.parent_[i];
      out.attr_[p] += out.attr_[i];
      for (std::size_t b = 0; b < nb; ++b) out.bins_[p * nb + b] += out.bins_[i * nb + b];
    }
}

void PackedMrg::prepare(PreparedMrg& out, const std::string& what) const { PackedPrepare::run(bytes_, out, what); }

}  // namespace topomatch
