#include "db/outcome_io.h"

#include <fmt/format.h>
#include <zlib.h>

#include <bit>
#include <cstring>
#include <type_traits>

#include "common/error.h"

namespace topomatch {

namespace {

constexpr char k_magic[4] = {'T', 'M', 'I', 'O'};
constexpr std::uint8_t k_skipped = 1, k_repaired = 2, k_ok = 4;

std::uint32_t crc32_of(std::span<const std::byte> bytes) {
  return static_cast<std::uint32_t>(
      crc32_z(crc32_z(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(bytes.data()), bytes.size()));
}

class Writer {
public:
  void raw(const void* p, std::size_t n) {
    const auto* b = static_cast<const std::byte*>(p);
    out_.insert(out_.end(), b, b + n);
  }
  void u8(std::uint8_t v) { out_.push_back(std::byte{v}); }
  void u32(std::uint32_t v) {
    for (int k = 0; k < 4; ++k) u8(static_cast<std::uint8_t>(v >> (8 * k)));
  }
  void u64(std::uint64_t v) {
    for (int k = 0; k < 8; ++k) u8(static_cast<std::uint8_t>(v >> (8 * k)));
  }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
  template <class Bytes>
  void bytes(const Bytes& b) {
    u64(b.size());
    raw(b.data(), b.size());
  }
  std::vector<std::byte> finish() {
    u32(crc32_of(out_));
    return std::move(out_);
  }

private:
  std::vector<std::byte> out_;
};

class Reader {
public:
  Reader(std::span<const std::byte> bytes, const std::string& what) : in_(bytes), what_(what) {}
  std::span<const std::byte> take(std::size_t n, const char* field) {
    if (n > in_.size() - at_) throw InputError(fmt::format("{}: truncated ({})", what_, field));
    auto out = in_.subspan(at_, n);
    at_ += n;
    return out;
  }
  std::uint8_t u8(const char* field) { return std::to_integer<std::uint8_t>(take(1, field)[0]); }
  std::uint32_t u32(const char* field) {
    auto b = take(4, field);
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k) v |= std::uint32_t{std::to_integer<std::uint8_t>(b[k])} << (8 * k);
    return v;
  }
  std::uint64_t u64(const char* field) {
    auto b = take(8, field);
    std::uint64_t v = 0;
    for (int k = 0; k < 8; ++k) v |= std::uint64_t{std::to_integer<std::uint8_t>(b[k])} << (8 * k);
    return v;
  }
  double f64(const char* field) { return std::bit_cast<double>(u64(field)); }
  template <class Byte>
  std::vector<Byte> bytes(const char* field) {
    const std::uint64_t n = u64(field);
    if (n > in_.size() - at_) throw InputError(fmt::format("{}: truncated ({}: {} bytes claimed)", what_, field, n));
    auto b = take(std::size_t(n), field);
    std::vector<Byte> out(b.size());
    if (!b.empty()) std::memcpy(out.data(), b.data(), b.size());
    return out;
  }
  std::string text(const char* field) {
    auto b = bytes<char>(field);
    return std::string(b.begin(), b.end());
  }
  std::size_t left() const { return in_.size() - at_; }

private:
  std::span<const std::byte> in_;
  std::size_t at_ = 0;
  const std::string& what_;
};

}  // namespace

std::vector<std::byte> encode_index_outcome(const IndexOutcome& outcome) {
  const ModelRecord& r = outcome.record;
  Writer w;
  w.raw(k_magic, 4);
  w.u32(index_outcome_version);
  w.u8(static_cast<std::uint8_t>((outcome.skipped ? k_skipped : 0) | (outcome.repaired ? k_repaired : 0) |
                                 (r.ok ? k_ok : 0)));
  for (const std::string* s : {&r.path, &r.name, &r.hash, &r.error}) w.bytes(*s);
  w.u64(r.size);
  for_each_field(r.stats, [&](const char*, const auto& v) {
    if constexpr (std::is_same_v<std::decay_t<decltype(v)>, double>) w.f64(v);
    else w.u64(v);
  });
  w.u64(r.rnodes);
  w.f64(r.build_ms);
  w.bytes(r.mrg);
  w.bytes(r.d2);
  w.bytes(r.search_sums);
  w.bytes(r.search_mrg);
  return w.finish();
}

IndexOutcome decode_index_outcome(std::span<const std::byte> bytes, const std::string& what) {
  if (bytes.size() < 4 + 4 + 1 + 4 || std::memcmp(bytes.data(), k_magic, 4) != 0)
    throw InputError(fmt::format("{}: not an index result (no TMIO header)", what));
  const std::span<const std::byte> payload = bytes.first(bytes.size() - 4);
  Reader tail(bytes.last(4), what);
  if (tail.u32("checksum") != crc32_of(payload)) throw InputError(fmt::format("{}: fails its checksum", what));
  Reader in(payload, what);
  in.take(4, "magic");
  const std::uint32_t version = in.u32("version");
  if (version != index_outcome_version)
    throw InputError(fmt::format("{}: index result version {} is not supported (this topomatch reads version {})", what,
                                 version, index_outcome_version));
  IndexOutcome out;
  const std::uint8_t flags = in.u8("flags");
  if (flags & ~(k_skipped | k_repaired | k_ok)) throw InputError(fmt::format("{}: unknown flags {}", what, flags));
  out.skipped = flags & k_skipped;
  out.repaired = flags & k_repaired;
  ModelRecord& r = out.record;
  r.ok = flags & k_ok;
  r.path = in.text("path");
  r.name = in.text("name");
  r.hash = in.text("hash");
  r.error = in.text("error");
  r.size = in.u64("size");
  for_each_field(r.stats, [&](const char* name, auto& v) {
    if constexpr (std::is_same_v<std::decay_t<decltype(v)>, double>) v = in.f64(name);
    else v = in.u64(name);
  });
  r.rnodes = in.u64("rnodes");
  r.build_ms = in.f64("build_ms");
  r.mrg = in.bytes<std::byte>("mrg");
  r.d2 = in.bytes<std::uint8_t>("d2");
  r.search_sums = in.bytes<std::byte>("search_sums");
  r.search_mrg = in.bytes<std::byte>("search_mrg");
  if (in.left() != 0) throw InputError(fmt::format("{}: {} bytes after the last field", what, in.left()));
  if (!out.skipped && r.path.empty()) throw InputError(fmt::format("{}: a record without a path", what));
  return out;
}

}  // namespace topomatch
