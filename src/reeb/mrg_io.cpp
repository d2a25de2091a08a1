#include "reeb/mrg_io.h"
#include "reeb/params.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <system_error>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <zlib.h>
#include <nlohmann/json.hpp>

#include "common/error.h"
#include "common/limits.h"
#include "common/safe_write.h"

namespace topomatch {
namespace {

constexpr std::uint32_t flag_parts = 1;
constexpr std::string_view json_format_tag = "topomatch-mrg";
constexpr std::uint32_t json_format_version = mrg_format_version;  // the same versions as the binary format

std::uint32_t crc32_of(std::span<const std::byte> bytes) {
  uLong crc = crc32_z(0L, Z_NULL, 0);
  return static_cast<std::uint32_t>(crc32_z(crc, reinterpret_cast<const Bytef*>(bytes.data()), bytes.size()));
}

// ---- binary writing -------------------------------------------------------

class Writer {
public:
  void raw(std::string_view s) {
    for (char c : s) out.push_back(static_cast<std::byte>(c));
  }
  void u8(std::uint8_t v) { out.push_back(static_cast<std::byte>(v)); }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::byte>((v >> (8 * i)) & 0xFF));
  }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::byte>((v >> (8 * i)) & 0xFF));
  }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
  void count(std::size_t n) {
    if (n > std::numeric_limits<std::uint32_t>::max()) throw InputError("MRG: too many elements to encode");
    u32(static_cast<std::uint32_t>(n));
  }
  std::vector<std::byte> out;
};

// ---- binary reading -------------------------------------------------------

class Reader {
public:
  Reader(std::span<const std::byte> bytes, const std::string& what) : bytes_(bytes), what_(what) {}

  [[noreturn]] void fail(const std::string& reason) const { throw InputError(what_ + ": " + reason); }

  std::size_t remaining() const { return bytes_.size() - pos_; }
  void need(std::size_t n, const char* field) const {
    if (n > remaining()) fail(fmt::format("truncated at byte {} reading {}", pos_, field));
  }
  std::uint8_t u8(const char* field) {
    need(1, field);
    return static_cast<std::uint8_t>(bytes_[pos_++]);
  }
  std::uint32_t u32(const char* field) {
    need(4, field);
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= std::uint32_t{static_cast<std::uint8_t>(bytes_[pos_ + i])} << (8 * i);
    pos_ += 4;
    return v;
  }
  std::uint64_t u64(const char* field) {
    need(8, field);
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= std::uint64_t{static_cast<std::uint8_t>(bytes_[pos_ + i])} << (8 * i);
    pos_ += 8;
    return v;
  }
  double f64(const char* field) { return std::bit_cast<double>(u64(field)); }
  bool boolean(const char* field) {
    std::uint8_t v = u8(field);
    if (v > 1) fail(fmt::format("{} is {}, not 0 or 1", field, v));
    return v == 1;
  }
  // A count of elements of `element_size` bytes each, checked against the bytes left.
  std::uint32_t count(std::size_t element_size, const char* field) {
    std::uint32_t n = u32(field);
    if (n > remaining() / element_size) fail(fmt::format("{} is {} but only {} bytes remain", field, n, remaining()));
    return n;
  }

private:
  std::span<const std::byte> bytes_;
  const std::string& what_;
  std::size_t pos_ = 0;
};

// Levels from level_offsets and children from parents; the rest is checked by validate_mrg.
void derive_structure(Mrg& mrg, const std::string& what) {
  const auto& off = mrg.level_offsets;
  if (off.empty() || off.front() != 0 || off.back() != mrg.nodes.size())
    throw InputError(what + ": level offsets do not cover the nodes");
  for (std::size_t level = 0; level + 1 < off.size(); ++level)
    if (off[level + 1] < off[level]) throw InputError(what + ": level offsets decrease");
  for (std::size_t level = 0; level + 1 < off.size(); ++level)
    for (std::uint32_t i = off[level]; i < off[level + 1]; ++i) mrg.nodes[i].level = static_cast<std::uint32_t>(level);
  const std::size_t n = mrg.nodes.size();
  mrg.child_offsets.assign(n + 1, 0);
  for (const RNode& node : mrg.nodes)
    if (node.parent.valid() && node.parent.index() < n) ++mrg.child_offsets[node.parent.index() + 1];
  for (std::size_t i = 0; i < n; ++i) mrg.child_offsets[i + 1] += mrg.child_offsets[i];
  mrg.children.assign(mrg.child_offsets[n], NodeId{});
  std::vector<std::uint32_t> fill(mrg.child_offsets.begin(), mrg.child_offsets.end() - 1);
  for (std::uint32_t i = 0; i < n; ++i) {
    const NodeId p = mrg.nodes[i].parent;
    if (p.valid() && p.index() < n) mrg.children[fill[p.index()]++] = NodeId(i);
  }
}

// ---- JSON -----------------------------------------------------------------

using ojson = nlohmann::ordered_json;

class JsonReader {
public:
  explicit JsonReader(const std::string& what) : what_(what) {}
  [[noreturn]] void fail(const std::string& reason) const { throw InputError(what_ + ": " + reason); }

  const ojson& field(const ojson& obj, const char* key, const std::string& where) const {
    if (!obj.is_object()) fail(where + " is not an object");
    auto it = obj.find(key);
    if (it == obj.end()) fail(fmt::format("{} has no \"{}\"", where, key));
    return *it;
  }
  std::uint64_t u64(const ojson& obj, const char* key, const std::string& where) const {
    const ojson& v = field(obj, key, where);
    if (!v.is_number_unsigned()) fail(fmt::format("{}.{} is not a non-negative integer", where, key));
    return v.get<std::uint64_t>();
  }
  std::uint32_t u32(const ojson& v, const std::string& where) const {
    if (!v.is_number_unsigned() || v.get<std::uint64_t>() > std::numeric_limits<std::uint32_t>::max())
      fail(where + " is not a 32-bit non-negative integer");
    return static_cast<std::uint32_t>(v.get<std::uint64_t>());
  }
  std::uint32_t u32(const ojson& obj, const char* key, const std::string& where) const {
    return u32(field(obj, key, where), where + "." + key);
  }
  double f64(const ojson& v, const std::string& where) const {
    if (!v.is_number()) fail(where + " is not a number");
    return v.get<double>();
  }
  double f64(const ojson& obj, const char* key, const std::string& where) const {
    return f64(field(obj, key, where), where + "." + key);
  }
  bool boolean(const ojson& obj, const char* key, const std::string& where) const {
    const ojson& v = field(obj, key, where);
    if (!v.is_boolean()) fail(fmt::format("{}.{} is not a boolean", where, key));
    return v.get<bool>();
  }
  const ojson& array(const ojson& obj, const char* key, const std::string& where) const {
    const ojson& v = field(obj, key, where);
    if (!v.is_array()) fail(fmt::format("{}.{} is not an array", where, key));
    return v;
  }
  std::vector<REdge> edges(const ojson& obj, const char* key) const {
    const ojson& arr = array(obj, key, "MRG");
    std::vector<REdge> out;
    out.reserve(arr.size());
    for (std::size_t k = 0; k < arr.size(); ++k) {
      const ojson& e = arr[k];
      const std::string where = fmt::format("{}[{}]", key, k);
      if (!e.is_array() || e.size() != 2) fail(where + " is not a pair [lower, upper]");
      out.push_back(REdge{NodeId(u32(e[0], where)), NodeId(u32(e[1], where))});
    }
    return out;
  }
  template <class T, class F>
  std::vector<T> list(const ojson& obj, const char* key, F&& convert) const {
    const ojson& arr = array(obj, key, "parts");
    std::vector<T> out;
    out.reserve(arr.size());
    for (std::size_t k = 0; k < arr.size(); ++k) out.push_back(convert(arr[k], fmt::format("parts.{}[{}]", key, k)));
    return out;
  }

private:
  const std::string& what_;
};

ojson edges_to_json(const std::vector<REdge>& edges) {
  ojson arr = ojson::array();
  for (const REdge& e : edges) arr.push_back(ojson::array({e.lower.value, e.upper.value}));
  return arr;
}

std::vector<std::byte> read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open for reading");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw InputError(path.string() + ": cannot determine the file size");
  if (static_cast<std::uint64_t>(size) > input_limits().max_input_bytes)
    throw InputError(fmt::format("{}: is larger than the limit of {} (--max-input-size)", path.string(),
                                 format_bytes(input_limits().max_input_bytes)));
  in.seekg(0, std::ios::beg);
  std::vector<std::byte> bytes(static_cast<std::size_t>(size));
  if (size > 0 && !in.read(reinterpret_cast<char*>(bytes.data()), size))
    throw InputError(path.string() + ": read error");
  return bytes;
}

bool starts_with_magic(std::span<const std::byte> bytes) {
  return bytes.size() >= mrg_magic.size() && std::memcmp(bytes.data(), mrg_magic.data(), mrg_magic.size()) == 0;
}

// A JSON object whose first key is "format" with the value "topomatch-mrg".
bool starts_like_mrg_json(std::string_view s) {
  std::size_t i = 0;
  auto skip = [&] {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
  };
  auto take = [&](std::string_view token) {
    skip();
    if (s.substr(i, token.size()) != token) return false;
    i += token.size();
    return true;
  };
  return take("{") && take("\"format\"") && take(":") && take("\"topomatch-mrg\"");
}

bool has_json_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".json";
}

// ---- parameters (both formats) -------------------------------------------------

// The format version that first recorded a parameter: older files get its
// default, today's behaviour.
std::uint32_t recorded_since(std::string_view key) {
  if (key == "denoise") return 2;
  if (key == "area_bins") return 3;
  if (key == "scalar_function" || key == "height_axis") return 4;
  if (key == "fill_holes") return 5;
  return 1;
}

// Written to JSON only for a scalar function other than mu.
bool is_text_key(std::string_view key) { return key == "scalar_function" || key == "height_axis"; }

// The ranges a reader enforces before building anything from the parameters;
// the scalar function and the axis are checked by validate_mrg.
template <class Fail>
void check_recorded_params(const MrgParams& p, Fail&& fail) {
  if (p.rnum < 1 || p.rnum > max_rnum) fail(fmt::format("rnum {} not in [1, {}]", p.rnum, max_rnum));
  if (!(p.denoise >= 0) || !std::isfinite(p.denoise)) fail(fmt::format("denoise {} is not finite and >= 0", p.denoise));
  if (!(p.fill_holes >= 0) || !std::isfinite(p.fill_holes))
    fail(fmt::format("fill_holes {} is not finite and >= 0", p.fill_holes));
  if (p.area_bins > max_area_bins) fail(fmt::format("area_bins {} not in [0, {}]", p.area_bins, max_area_bins));
}

constexpr std::pair<AttributeBit, std::string_view> attribute_bits[] = {
    {attribute_a, "a"}, {attribute_l, "l"}, {attribute_area_bins, "bins"}};

std::vector<std::string> attribute_names(std::uint32_t set) {
  std::vector<std::string> out;
  for (const auto& [bit, name] : attribute_bits)
    if (set & bit) out.emplace_back(name);
  return out;
}

// Version 4 records the attribute set; this build reads the attributes it
// knows, in the combinations its parameters produce.
template <class Fail>
void check_attribute_set(std::uint32_t set, const MrgParams& params, Fail&& fail) {
  if (set & ~known_attributes)
    fail(fmt::format("attributes {:#x} include some this build does not know (it knows a, l, bins)", set));
  if (set != attribute_set(params))
    fail(
        fmt::format("attributes {} do not match area_bins {}", fmt::join(attribute_names(set), ","), params.area_bins));
}

void write_params(Writer& w, const MrgParams& p) {
  w.u32(p.rnum);
  w.f64(p.base_radius_factor);
  w.u8(p.resample ? 1 : 0);
  w.f64(p.resample_factor);
  w.u8(p.shortcut_edges ? 1 : 0);
  w.f64(p.denoise);
  w.u32(p.area_bins);
  w.u32(static_cast<std::uint32_t>(p.scalar_function));
  for (double x : p.height_axis) w.f64(x);
  w.u32(attribute_set(p));
  w.f64(p.fill_holes);
}

void read_params(Reader& in, std::uint32_t version, MrgParams& p) {
  auto fail = [&](const std::string& reason) { in.fail(reason); };
  p.rnum = in.u32("rnum");
  p.base_radius_factor = in.f64("base_radius_factor");
  p.resample = in.boolean("resample");
  p.resample_factor = in.f64("resample_factor");
  p.shortcut_edges = in.boolean("shortcut_edges");
  if (version >= 2) p.denoise = in.f64("denoise");
  if (version >= 3) p.area_bins = in.u32("area_bins");
  check_recorded_params(p, fail);
  if (version < 4) return;
  p.scalar_function = static_cast<ScalarFunction>(in.u32("scalar_function"));  // known ones: validate_mrg
  for (double& x : p.height_axis) x = in.f64("height_axis");
  check_attribute_set(in.u32("attributes"), p, fail);
  if (version < 5) return;
  p.fill_holes = in.f64("fill_holes");
  check_recorded_params(p, fail);
}

// ---- binary sections --------------------------------------------------------

struct BinaryHeader {
  std::uint32_t version = 0;
  std::span<const std::byte> body;  // everything before the checksum
};

// Magic, version and checksum; the body is parsed from its start.
BinaryHeader open_binary(std::span<const std::byte> bytes, const std::string& what) {
  Reader r(bytes, what);
  if (!starts_with_magic(bytes)) r.fail("not a binary MRG (wrong magic)");
  if (bytes.size() < mrg_magic.size() + 4 + 4) r.fail("truncated header");
  Reader head(bytes.subspan(mrg_magic.size()), what);
  const std::uint32_t version = head.u32("version");
  if (version < 1 || version > mrg_format_version)
    r.fail(fmt::format("unsupported binary MRG version {} (this build reads 1 to {})", version, mrg_format_version));
  const std::size_t body = bytes.size() - 4;
  if (body < mrg_magic.size() + 8) r.fail("truncated header");
  Reader trailer(bytes.subspan(body), what);
  const std::uint32_t stored_crc = trailer.u32("checksum");
#ifndef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION  // let the fuzzer reach the parser behind the checksum
  if (stored_crc != crc32_of(bytes.first(body))) r.fail("checksum mismatch (file corrupt or truncated)");
#else
  (void)stored_crc;
#endif
  return {version, bytes.first(body)};
}

// Level offsets, nodes, R-edges and area bins.
void read_graph(Reader& in, Mrg& mrg) {
  mrg.level_offsets.resize(mrg.params.rnum + 1);
  for (std::uint32_t& off : mrg.level_offsets) off = in.u32("level offsets");
  mrg.nodes.resize(in.count(48, "node count"));
  for (RNode& n : mrg.nodes) {
    n.range = in.u32("node range");
    n.parent = NodeId(in.u32("node parent"));
    n.attr.a = in.f64("node a");
    n.attr.l = in.f64("node l");
    n.area = in.f64("node area");
    n.mu_min = in.f64("node mu_min");
    n.mu_max = in.f64("node mu_max");
  }
  for (auto* list : {&mrg.edges, &mrg.cross_edges}) {
    list->resize(in.count(8, "edge count"));
    for (REdge& e : *list) {
      e.lower = NodeId(in.u32("edge"));
      e.upper = NodeId(in.u32("edge"));
    }
  }
  if (mrg.params.area_bins > 0) {
    if (in.remaining() / 8 / mrg.params.area_bins < mrg.nodes.size()) in.fail("truncated area bins");
    mrg.area_bins.resize(mrg.nodes.size() * mrg.params.area_bins);
    for (double& v : mrg.area_bins) v = in.f64("area bin");
  }
}

void read_parts(Reader& in, Mrg& mrg) {
  mrg.vertex_mu_n.resize(in.count(8, "vertex count"));
  for (double& v : mrg.vertex_mu_n) v = in.f64("vertex mu_n");
  mrg.part_offsets.resize(in.count(4, "part offset count"));
  for (std::uint32_t& v : mrg.part_offsets) v = in.u32("part offset");
  mrg.part_triangles.resize(in.count(4, "part triangle count"));
  for (std::uint32_t& v : mrg.part_triangles) v = in.u32("part triangle");
  if (mrg.part_offsets.empty()) in.fail("parts flag set but no part offsets");
}

// ---- JSON sections ----------------------------------------------------------

std::uint32_t json_version(const JsonReader& r, const ojson& j) {
  if (!j.is_object()) r.fail("not a JSON object");
  const ojson& format = r.field(j, "format", "MRG");
  if (!format.is_string() || format.get<std::string>() != json_format_tag)
    r.fail("not a topomatch MRG (\"format\" is not \"topomatch-mrg\")");
  const std::uint64_t version = r.u64(j, "version", "MRG");
  if (version < 1 || version > json_format_version)
    r.fail(fmt::format("unsupported JSON MRG version {} (this build reads 1 to {})", version, json_format_version));
  return static_cast<std::uint32_t>(version);
}

template <class T>
void read_json_param(const JsonReader& r, const ojson& params, const std::string& key, T& field) {
  if constexpr (std::is_same_v<T, bool>) {
    field = r.boolean(params, key.c_str(), "params");
  } else if constexpr (std::is_same_v<T, double>) {
    field = r.f64(params, key.c_str(), "params");
  } else if constexpr (std::is_same_v<T, std::uint32_t>) {
    field = r.u32(params, key.c_str(), "params");
  } else if constexpr (std::is_same_v<T, ScalarFunction>) {
    const ojson& v = r.field(params, key.c_str(), "params");
    if (!v.is_string()) r.fail("params." + key + " is not a string");
    try {
      param_from_text(v.get<std::string>(), field);
    } catch (const InputError& e) {
      r.fail(fmt::format("params.{}: {}", key, e.what()));
    }
  } else {
    static_assert(std::is_same_v<T, Direction>);
    const ojson& v = r.field(params, key.c_str(), "params");
    if (!v.is_array() || v.size() != 3) r.fail("params." + key + " is not an array of 3 numbers");
    for (std::size_t i = 0; i < 3; ++i) field[i] = r.f64(v[i], fmt::format("params.{}[{}]", key, i));
  }
}

void check_attributes(const JsonReader& r, const ojson& names, const MrgParams& params) {
  std::uint32_t set = 0;
  for (std::size_t k = 0; k < names.size(); ++k) {
    const ojson& name = names[k];
    const auto* it = std::find_if(std::begin(attribute_bits), std::end(attribute_bits), [&](const auto& b) {
      return name.is_string() && name.get<std::string>() == b.second;
    });
    if (it == std::end(attribute_bits))
      r.fail(fmt::format("attributes[{}] is {}, not an attribute this build knows (a, l, bins)", k, name.dump()));
    set |= it->first;
  }
  check_attribute_set(set, params, [&](const std::string& reason) { r.fail(reason); });
}

void read_json_node(const JsonReader& r, const ojson& jn, const std::string& nw, Mrg& mrg) {
  if (r.u32(jn, "id", nw) != mrg.nodes.size()) r.fail(nw + ".id is not its position");
  RNode n;
  n.range = r.u32(jn, "range", nw);
  n.attr.a = r.f64(jn, "a", nw);
  n.attr.l = r.f64(jn, "l", nw);
  n.area = r.f64(jn, "area", nw);
  n.mu_min = r.f64(jn, "mu_min", nw);
  n.mu_max = r.f64(jn, "mu_max", nw);
  const ojson& parent = r.field(jn, "parent", nw);
  if (!parent.is_null()) n.parent = NodeId(r.u32(parent, nw + ".parent"));
  mrg.nodes.push_back(n);
  if (mrg.params.area_bins > 0) {
    const auto bins = r.list<double>(jn, "bins", [&](const ojson& v, const std::string& at) { return r.f64(v, at); });
    if (bins.size() != mrg.params.area_bins)
      r.fail(fmt::format("{}.bins has {} values, not {}", nw, bins.size(), mrg.params.area_bins));
    mrg.area_bins.insert(mrg.area_bins.end(), bins.begin(), bins.end());
  }
}

void read_json_levels(const JsonReader& r, const ojson& levels, Mrg& mrg) {
  if (levels.size() != mrg.params.rnum) r.fail(fmt::format("{} levels for rnum {}", levels.size(), mrg.params.rnum));
  mrg.level_offsets.push_back(0);
  for (std::size_t level = 0; level < levels.size(); ++level) {
    const std::string where = fmt::format("levels[{}]", level);
    if (r.u32(levels[level], "level", where) != level) r.fail(where + ".level is out of order");
    const ojson& nodes = r.array(levels[level], "nodes", where);
    for (std::size_t k = 0; k < nodes.size(); ++k)
      read_json_node(r, nodes[k], fmt::format("{}.nodes[{}]", where, k), mrg);
    if (mrg.nodes.size() > std::numeric_limits<std::uint32_t>::max()) r.fail("too many nodes");
    mrg.level_offsets.push_back(static_cast<std::uint32_t>(mrg.nodes.size()));
  }
}

void read_json_parts(const JsonReader& r, const ojson& parts, Mrg& mrg) {
  auto as_u32 = [&](const ojson& v, const std::string& where) { return r.u32(v, where); };
  mrg.vertex_mu_n =
      r.list<double>(parts, "vertex_mu_n", [&](const ojson& v, const std::string& where) { return r.f64(v, where); });
  mrg.part_offsets = r.list<std::uint32_t>(parts, "part_offsets", as_u32);
  mrg.part_triangles = r.list<std::uint32_t>(parts, "part_triangles", as_u32);
  if (mrg.part_offsets.empty()) r.fail("parts without part_offsets");
}

}  // namespace

nlohmann::ordered_json mrg_params_to_json(const MrgParams& p) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for_each_param(p, [&](const ParamSpec& spec, const auto& field) {
    using T = std::decay_t<decltype(field)>;
    if constexpr (is_text_param<T>) {
      if (p.scalar_function == ScalarFunction::mu) return;  // absent means mu (and the outputs of mu stay as they were)
      if constexpr (std::is_same_v<T, ScalarFunction>) j[std::string(spec.json)] = param_to_text(field);
      else j[std::string(spec.json)] = field;
    } else if (spec.json == "fill_holes" && p.fill_holes == 0) {
      return;  // absent means off, so the outputs of the paper's pipeline stay as they were
    } else {
      j[std::string(spec.json)] = field;
    }
  });
  return j;
}

std::vector<std::byte> encode_mrg(const Mrg& mrg, bool with_parts) {
  validate_mrg(mrg, "MRG to encode");
  const bool parts = with_parts && mrg.has_parts();
  Writer w;
  w.raw(mrg_magic);
  w.u32(mrg_format_version);
  w.u32(parts ? flag_parts : 0);
  write_params(w, mrg.params);
  for_each_field(mrg.stats, [&](const char*, const auto& v) {
    if constexpr (std::is_same_v<std::decay_t<decltype(v)>, double>) w.f64(v);
    else w.u64(v);
  });
  for (std::uint32_t off : mrg.level_offsets) w.u32(off);
  w.count(mrg.nodes.size());
  for (const RNode& n : mrg.nodes) {
    w.u32(n.range);
    w.u32(n.parent.value);
    w.f64(n.attr.a);
    w.f64(n.attr.l);
    w.f64(n.area);
    w.f64(n.mu_min);
    w.f64(n.mu_max);
  }
  for (const auto* list : {&mrg.edges, &mrg.cross_edges}) {
    w.count(list->size());
    for (const REdge& e : *list) {
      w.u32(e.lower.value);
      w.u32(e.upper.value);
    }
  }
  for (double v : mrg.area_bins) w.f64(v);
  if (parts) {
    w.count(mrg.vertex_mu_n.size());
    for (double v : mrg.vertex_mu_n) w.f64(v);
    w.count(mrg.part_offsets.size());
    for (std::uint32_t v : mrg.part_offsets) w.u32(v);
    w.count(mrg.part_triangles.size());
    for (std::uint32_t v : mrg.part_triangles) w.u32(v);
  }
  w.u32(crc32_of(w.out));
  return std::move(w.out);
}

Mrg decode_mrg(std::span<const std::byte> bytes, const std::string& what) {
  const BinaryHeader header = open_binary(bytes, what);
  Reader in(header.body, what);
  for (std::size_t i = 0; i < mrg_magic.size(); ++i) in.u8("magic");
  in.u32("version");
  const std::uint32_t flags = in.u32("flags");
  if (flags & ~flag_parts) in.fail(fmt::format("unknown flags {:#x}", flags));
  Mrg mrg;
  read_params(in, header.version, mrg.params);
  for_each_field(mrg.stats, [&](const char* name, auto& v) {
    if constexpr (std::is_same_v<std::decay_t<decltype(v)>, double>) v = in.f64(name);
    else v = in.u64(name);
  });
  read_graph(in, mrg);
  if (flags & flag_parts) read_parts(in, mrg);
  if (in.remaining() != 0) in.fail(fmt::format("{} unexpected bytes after the data", in.remaining()));
  derive_structure(mrg, what);
  validate_mrg(mrg, what);
  return mrg;
}

std::string mrg_to_json(const Mrg& mrg, bool with_parts, int indent) {
  validate_mrg(mrg, "MRG to write");
  ojson j;
  j["format"] = json_format_tag;
  j["version"] = json_format_version;
  j["params"] = mrg_params_to_json(mrg.params);
  j["attributes"] = attribute_names(attribute_set(mrg.params));
  ojson& stats = j["stats"] = ojson::object();
  for_each_field(mrg.stats, [&](const char* name, const auto& v) { stats[name] = v; });
  ojson levels = ojson::array();
  for (std::uint32_t level = 0; level < mrg.rnum(); ++level) {
    ojson nodes = ojson::array();
    for (std::uint32_t i = mrg.level_begin(level); i < mrg.level_end(level); ++i) {
      const RNode& n = mrg.nodes[i];
      nodes.push_back({{"id", i},
                       {"range", n.range},
                       {"a", n.attr.a},
                       {"l", n.attr.l},
                       {"area", n.area},
                       {"mu_min", n.mu_min},
                       {"mu_max", n.mu_max},
                       {"parent", n.parent.valid() ? ojson(n.parent.value) : ojson(nullptr)}});
      if (const std::uint32_t nb = mrg.params.area_bins; nb > 0)
        nodes.back()["bins"] = std::vector<double>(mrg.area_bins.begin() + std::ptrdiff_t{i} * nb,
                                                   mrg.area_bins.begin() + std::ptrdiff_t{i + 1} * nb);
    }
    levels.push_back({{"level", level}, {"nodes", std::move(nodes)}});
  }
  j["levels"] = std::move(levels);
  j["edges"] = edges_to_json(mrg.edges);
  j["cross_edges"] = edges_to_json(mrg.cross_edges);
  if (with_parts && mrg.has_parts())
    j["parts"] = {
        {"vertex_mu_n", mrg.vertex_mu_n}, {"part_offsets", mrg.part_offsets}, {"part_triangles", mrg.part_triangles}};
  return j.dump(indent);
}

MrgParams mrg_params_from_json(const nlohmann::ordered_json& params, std::uint32_t version, const std::string& what) {
  const JsonReader r(what);
  if (!params.is_object()) r.fail("params is not an object");
  MrgParams p;
  for_each_param(p, [&](const ParamSpec& spec, auto& field) {
    const std::string key(spec.json);
    const bool required = recorded_since(key) <= version && !is_text_key(key) && key != "fill_holes";
    if (required || params.contains(key)) read_json_param(r, params, key, field);
  });
  if (p.scalar_function == ScalarFunction::height && !params.contains("height_axis"))
    r.fail("params has scalar_function height but no \"height_axis\"");
  check_recorded_params(p, [&](const std::string& reason) { r.fail("params." + reason); });
  return p;
}

Mrg mrg_from_json(std::string_view text, const std::string& what) {
  JsonReader r(what);
  ojson j;
  try {
    j = ojson::parse(text.begin(), text.end());
  } catch (const nlohmann::json::exception& e) {
    r.fail(std::string("malformed JSON: ") + e.what());
  }
  try {
    const std::uint32_t version = json_version(r, j);
    Mrg mrg;
    mrg.params = mrg_params_from_json(r.field(j, "params", "MRG"), version, what);
    if (version >= 4) check_attributes(r, r.array(j, "attributes", "MRG"), mrg.params);
    const ojson& stats = r.field(j, "stats", "MRG");
    for_each_field(mrg.stats, [&](const char* name, auto& v) {
      if constexpr (std::is_same_v<std::decay_t<decltype(v)>, double>) v = r.f64(stats, name, "stats");
      else v = r.u64(stats, name, "stats");
    });
    read_json_levels(r, r.array(j, "levels", "MRG"), mrg);
    mrg.edges = r.edges(j, "edges");
    mrg.cross_edges = r.edges(j, "cross_edges");
    if (j.contains("parts")) read_json_parts(r, j["parts"], mrg);
    derive_structure(mrg, what);
    validate_mrg(mrg, what);
    return mrg;
  } catch (const nlohmann::json::exception& e) {
    r.fail(std::string("invalid MRG JSON: ") + e.what());
  }
}

void save_mrg(const std::filesystem::path& path, const Mrg& mrg, bool with_parts) {
  if (is_stdout_path(path) || has_json_extension(path))
    write_file_safely(path, mrg_to_json(mrg, with_parts, 1), /*allow_stdout=*/true);
  else write_file_safely(path, encode_mrg(mrg, with_parts));
}

Mrg load_mrg(const std::filesystem::path& path) {
  const std::vector<std::byte> bytes = read_file(path);
  if (starts_with_magic(bytes)) return decode_mrg(bytes, path.string());
  std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first != std::string_view::npos && text[first] == '{') return mrg_from_json(text, path.string());
  throw InputError(path.string() + ": not an MRG file (neither the binary magic nor a JSON object)");
}

bool looks_like_mrg_file(const std::filesystem::path& path) {
  try {
    std::ifstream in(path, std::ios::binary);
    if (!in) return false;
    char head[256];
    in.read(head, sizeof head);
    const std::size_t n = static_cast<std::size_t>(in.gcount());
    if (n >= mrg_magic.size() && std::string_view(head, mrg_magic.size()) == mrg_magic) return true;
    return starts_like_mrg_json(std::string_view(head, n));
  } catch (...) {
    return false;
  }
}

}  // namespace topomatch
