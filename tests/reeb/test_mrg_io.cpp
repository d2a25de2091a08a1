// MRG binary and JSON formats: bit-exact round trips and a corpus of corrupt
// inputs, each rejected with InputError. Also validate_mrg on broken graphs.

#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>

#include <zlib.h>

#include "common/error.h"
#include "mesh/generate.h"
#include "reeb/build.h"
#include "reeb/mrg_io.h"
#include "reeb/test_build_util.h"
#include "testing/testing.h"

namespace topomatch {
namespace {

constexpr std::uint32_t rnum = 5;

Mrg sample_mrg() {
  TriMesh torus = make_torus(1.0, 0.3, 24, 12);
  Mrg mrg = build_mrg(torus, test::height_mu(torus, 0), {.rnum = rnum});
  mrg.params.base_radius_factor = 0.1 + 1e-17;
  mrg.params.resample = false;
  mrg.params.resample_factor = 1.0 / 3.0;
  mrg.stats.vertices_resampled = 12345;
  mrg.stats.dropped_triangles = 7;
  mrg.stats.welded_vertices = 3;
  mrg.stats.shortcut_edges = 11;
  mrg.stats.base_vertices = 150;
  mrg.stats.components = 1;
  mrg.params.denoise = 0.1 + 0.2;  // 0.30000000000000004, not a short decimal
  return mrg;
}

bool same_bits(double x, double y) { return std::bit_cast<std::uint64_t>(x) == std::bit_cast<std::uint64_t>(y); }

void expect_identical(const Mrg& x, const Mrg& y, bool parts) {
  EXPECT_EQ(x.params.rnum, y.params.rnum);
  EXPECT_TRUE(same_bits(x.params.base_radius_factor, y.params.base_radius_factor));
  EXPECT_EQ(x.params.resample, y.params.resample);
  EXPECT_TRUE(same_bits(x.params.resample_factor, y.params.resample_factor));
  EXPECT_EQ(x.params.shortcut_edges, y.params.shortcut_edges);
  EXPECT_TRUE(same_bits(x.params.denoise, y.params.denoise));
  EXPECT_EQ(x.params.area_bins, y.params.area_bins);
  EXPECT_EQ(x.params.scalar_function, y.params.scalar_function);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(same_bits(x.params.height_axis[i], y.params.height_axis[i]));
  EXPECT_EQ(x.stats, y.stats);
  EXPECT_TRUE(same_bits(x.stats.area, y.stats.area));
  ASSERT_EQ(x.nodes.size(), y.nodes.size());
  for (std::size_t i = 0; i < x.nodes.size(); ++i) {
    const RNode &a = x.nodes[i], &b = y.nodes[i];
    EXPECT_EQ(a.level, b.level);
    EXPECT_EQ(a.range, b.range);
    EXPECT_EQ(a.parent, b.parent);
    for (auto [p, q] : {std::pair{a.attr.a, b.attr.a},
                        {a.attr.l, b.attr.l},
                        {a.area, b.area},
                        {a.mu_min, b.mu_min},
                        {a.mu_max, b.mu_max}})
      EXPECT_TRUE(same_bits(p, q)) << "node " << i;
  }
  EXPECT_EQ(x.level_offsets, y.level_offsets);
  EXPECT_EQ(x.child_offsets, y.child_offsets);
  EXPECT_EQ(x.children, y.children);
  EXPECT_EQ(x.edges, y.edges);
  EXPECT_EQ(x.cross_edges, y.cross_edges);
  if (parts) {
    ASSERT_EQ(x.vertex_mu_n.size(), y.vertex_mu_n.size());
    for (std::size_t v = 0; v < x.vertex_mu_n.size(); ++v) EXPECT_TRUE(same_bits(x.vertex_mu_n[v], y.vertex_mu_n[v]));
    EXPECT_EQ(x.part_offsets, y.part_offsets);
    EXPECT_EQ(x.part_triangles, y.part_triangles);
  } else {
    EXPECT_FALSE(y.has_parts());
    EXPECT_TRUE(y.vertex_mu_n.empty());
    EXPECT_TRUE(y.part_triangles.empty());
  }
}

// ---- binary patching helpers ------------------------------------------------

void put_u32(std::vector<std::byte>& b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + i] = static_cast<std::byte>((v >> (8 * i)) & 0xFF);
}
void put_u64(std::vector<std::byte>& b, std::size_t at, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) b[at + i] = static_cast<std::byte>((v >> (8 * i)) & 0xFF);
}
void fix_crc(std::vector<std::byte>& b) {
  uLong crc = crc32(0L, Z_NULL, 0);
  crc = crc32(crc, reinterpret_cast<const Bytef*>(b.data()), static_cast<uInt>(b.size() - 4));
  put_u32(b, b.size() - 4, static_cast<std::uint32_t>(crc));
}

// Offsets of the layout in docs/mrg.md.
constexpr std::size_t off_version = 8, off_flags = 12, off_rnum = 16, off_resample = 28, off_denoise = 38;
constexpr std::size_t off_area_bins = 46, off_scalar_function = 50, off_height_axis = 54, off_attributes = 78;
constexpr std::size_t off_fill_holes = 82;
constexpr std::size_t v4_block = 32;  // scalar function, height axis, attribute set
constexpr std::size_t v5_block = 8;   // fill_holes
constexpr std::size_t off_levels = 162;
constexpr std::size_t off_node_count = off_levels + 4 * (rnum + 1);
constexpr std::size_t off_nodes = off_node_count + 4;
constexpr std::size_t node_size = 48;

std::size_t off_edge_count(const Mrg& m) { return off_nodes + node_size * m.nodes.size(); }

void expect_rejected(const std::vector<std::byte>& bytes, const std::string& why) {
  try {
    decode_mrg(bytes, "corrupt.tmrg");
    ADD_FAILURE() << "accepted: " << why;
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("corrupt.tmrg: ", 0), 0u) << e.what();
  }
}

TEST(MrgBinary, RoundTripIsBitExact) {
  const Mrg mrg = sample_mrg();
  for (bool parts : {true, false}) {
    const auto bytes = encode_mrg(mrg, parts);
    expect_identical(mrg, decode_mrg(bytes), parts);
    EXPECT_EQ(encode_mrg(decode_mrg(bytes), parts), bytes);  // and the encoding is canonical
  }
  EXPECT_LT(encode_mrg(mrg, false).size(), encode_mrg(mrg, true).size());
}

// Version 4 (before fill_holes): the same layout without the 8 bytes at
// off_fill_holes, cut out of a version 5 encoding with fill_holes 0.
std::vector<std::byte> as_version_4(std::vector<std::byte> bytes) {
  bytes.erase(bytes.begin() + off_fill_holes, bytes.begin() + off_fill_holes + v5_block);
  put_u32(bytes, off_version, 4);
  fix_crc(bytes);
  return bytes;
}

// Version 3 (before section 7's choices): the version 4 layout without the 32
// bytes at off_scalar_function, for mu.
std::vector<std::byte> as_version_3(std::vector<std::byte> bytes) {
  bytes = as_version_4(std::move(bytes));
  bytes.erase(bytes.begin() + off_scalar_function, bytes.begin() + off_scalar_function + v4_block);
  put_u32(bytes, off_version, 3);
  fix_crc(bytes);
  return bytes;
}

// Version 1 (before params.denoise and params.area_bins): the version 3
// layout without the 12 bytes at off_denoise, for an MRG without area bins.
std::vector<std::byte> as_version_1(std::vector<std::byte> bytes) {
  bytes = as_version_3(std::move(bytes));
  bytes.erase(bytes.begin() + off_denoise, bytes.begin() + off_denoise + 12);
  put_u32(bytes, off_version, 1);
  fix_crc(bytes);
  return bytes;
}

TEST(MrgBinary, ReadsVersion1WithDenoiseOff) {
  Mrg mrg = sample_mrg();
  mrg.params.denoise = 0;
  for (bool parts : {true, false}) {
    const auto v2 = encode_mrg(mrg, parts);
    const auto v1 = as_version_1(v2);
    ASSERT_EQ(v1.size() + 12 + v4_block + v5_block, v2.size());
    const Mrg read = decode_mrg(v1, "old.tmrg");
    expect_identical(mrg, read, parts);
    EXPECT_EQ(read.params.denoise, 0.0);
    EXPECT_EQ(encode_mrg(read, parts), v2);  // written again as version 5
  }
  // A version 1 file with the denoise and area_bins bytes left in is rejected (12 unexpected bytes).
  auto bad = encode_mrg(mrg, false);
  put_u32(bad, off_version, 1);
  fix_crc(bad);
  expect_rejected(bad, "version 1 with a denoise field");
}

// Version 2 (before params.area_bins): the 4 bytes at off_area_bins cut out.
TEST(MrgBinary, ReadsVersion2WithoutAreaBins) {
  const Mrg mrg = sample_mrg();
  auto bytes = encode_mrg(mrg, true);
  const auto v4 = bytes;
  bytes = as_version_3(bytes);
  bytes.erase(bytes.begin() + off_area_bins, bytes.begin() + off_area_bins + 4);
  put_u32(bytes, off_version, 2);
  fix_crc(bytes);
  const Mrg read = decode_mrg(bytes, "v2.tmrg");
  expect_identical(mrg, read, true);
  EXPECT_EQ(read.params.area_bins, 0u);
  EXPECT_EQ(encode_mrg(read, true), v4);
}

// Version 3 (before section 7's choices): read as mu with the attributes a
// and l (and the bins when area_bins > 0), written again as version 4 with
// only the header fields added.
TEST(MrgBinary, ReadsVersion3AsMu) {
  Mrg mrg = sample_mrg();
  for (std::uint32_t bins : {0u, 2u}) {
    mrg.params.area_bins = bins;
    mrg.area_bins.clear();
    for (const RNode& n : mrg.nodes)
      for (std::uint32_t b = 0; b < bins; ++b) mrg.area_bins.push_back(n.attr.a / bins);
    const auto v4 = encode_mrg(mrg, true);
    const Mrg read = decode_mrg(as_version_3(v4), "v3.tmrg");
    expect_identical(mrg, read, true);
    EXPECT_EQ(read.params.scalar_function, ScalarFunction::mu);
    EXPECT_EQ(read.params.height_axis, MrgParams{}.height_axis);
    EXPECT_EQ(read.area_bins, mrg.area_bins);
    EXPECT_EQ(encode_mrg(read, true), v4);
  }
}

// Version 4 records the scalar function and its axis; the height function
// round-trips bit for bit in both formats.
TEST(MrgBinary, HeightFunctionRoundTrips) {
  Mrg mrg = sample_mrg();
  mrg.params.scalar_function = ScalarFunction::height;
  mrg.params.height_axis = {1 / std::sqrt(2.0), 0.0, -1 / std::sqrt(2.0)};
  const auto bytes = encode_mrg(mrg, true);
  EXPECT_EQ(static_cast<std::uint8_t>(bytes[off_scalar_function]), 1u);
  const Mrg read = decode_mrg(bytes);
  expect_identical(mrg, read, true);
  EXPECT_EQ(read.params, mrg.params);
  const std::string text = mrg_to_json(mrg, false);
  EXPECT_NE(text.find("\"area_bins\":0,\"scalar_function\":\"height\",\"height_axis\":[0.7071067811865475,"),
            std::string::npos)
      << text.substr(0, 300);
  EXPECT_EQ(mrg_from_json(text).params, mrg.params);
}

// A file that records a scalar function, or attributes, this build does not
// know is refused with a message that says so.
TEST(MrgBinary, RefusesUnknownScalarFunctionAndAttributes) {
  const auto good = encode_mrg(sample_mrg(), false);
  auto message = [](const std::vector<std::byte>& bytes) {
    try {
      decode_mrg(bytes, "future.tmrg");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  auto bad = good;
  put_u32(bad, off_scalar_function, 2);
  fix_crc(bad);
  EXPECT_EQ(message(bad), "future.tmrg: scalar function 2 is unknown to this build (it knows 0 = mu, 1 = height)");
  bad = good;
  put_u32(bad, off_attributes, attribute_a | attribute_l | 8);
  fix_crc(bad);
  EXPECT_NE(message(bad).find("attributes 0xb include some this build does not know"), std::string::npos)
      << message(bad);
  bad = good;
  put_u32(bad, off_attributes, attribute_a | attribute_l | attribute_area_bins);
  fix_crc(bad);
  EXPECT_NE(message(bad).find("do not match area_bins 0"), std::string::npos) << message(bad);
  bad = good;
  put_u64(bad, off_height_axis, std::bit_cast<std::uint64_t>(1.0));  // (1, 0, 1): not a unit vector
  fix_crc(bad);
  EXPECT_NE(message(bad).find("is not a unit vector"), std::string::npos) << message(bad);
  bad = good;
  put_u64(bad, off_height_axis + 16, std::bit_cast<std::uint64_t>(-1.0));  // (0, 0, -1) recorded for mu
  fix_crc(bad);
  EXPECT_NE(message(bad).find("recorded for the scalar function mu"), std::string::npos) << message(bad);
}

// Area bins (section 7): stored after the cross edges, bit-exact in both formats.
TEST(MrgBinary, AreaBinsRoundTrip) {
  Mrg mrg = sample_mrg();
  mrg.params.area_bins = 2;
  for (const RNode& n : mrg.nodes) {
    mrg.area_bins.push_back(n.attr.a * 0.25);
    mrg.area_bins.push_back(n.attr.a - n.attr.a * 0.25);
  }
  const auto bytes = encode_mrg(mrg, false);
  const Mrg read = decode_mrg(bytes);
  EXPECT_EQ(read.params.area_bins, 2u);
  EXPECT_EQ(read.area_bins, mrg.area_bins);
  EXPECT_EQ(mrg_from_json(mrg_to_json(mrg, false)).area_bins, mrg.area_bins);
  EXPECT_EQ(bytes.size(), encode_mrg(sample_mrg(), false).size() + 8 * mrg.area_bins.size());
  // Bins that do not sum to a(m) are refused.
  Mrg bad = mrg;
  bad.area_bins[0] += 0.01;
  EXPECT_THROW(validate_mrg(bad), InputError);
  bad = mrg;
  bad.area_bins.pop_back();
  EXPECT_THROW(validate_mrg(bad), InputError);
}

TEST(MrgBinary, SameInputGivesSameBytes) { EXPECT_EQ(encode_mrg(sample_mrg()), encode_mrg(sample_mrg())); }

TEST(MrgBinary, LayoutMatchesDocumentation) {
  const Mrg mrg = sample_mrg();
  const auto bytes = encode_mrg(mrg, false);
  EXPECT_EQ(std::memcmp(bytes.data(), "TMRG\r\n\x1a\n", 8), 0);
  EXPECT_EQ(static_cast<std::uint8_t>(bytes[off_version]), 5u);
  EXPECT_EQ(mrg_format_version, 5u);
  EXPECT_EQ(static_cast<std::uint8_t>(bytes[off_scalar_function]), 0u);          // mu
  EXPECT_EQ(static_cast<std::uint8_t>(bytes[off_height_axis + 16 + 7]), 0x3Fu);  // z of (0, 0, 1): 1.0
  EXPECT_EQ(static_cast<std::uint8_t>(bytes[off_attributes]), attribute_a | attribute_l);
  std::uint64_t denoise_bits = 0;
  for (int i = 0; i < 8; ++i)
    denoise_bits |= std::uint64_t{static_cast<std::uint8_t>(bytes[off_denoise + i])} << (8 * i);
  EXPECT_TRUE(same_bits(std::bit_cast<double>(denoise_bits), mrg.params.denoise));
  EXPECT_EQ(static_cast<std::uint8_t>(bytes[off_rnum]), rnum);
  EXPECT_EQ(static_cast<std::uint8_t>(bytes[off_node_count]), mrg.nodes.size() & 0xFF);
  EXPECT_EQ(bytes.size(), off_edge_count(mrg) + 4 + 8 * mrg.edges.size() + 4 + 8 * mrg.cross_edges.size() + 4);
}

TEST(MrgBinary, RejectsEveryTruncation) {
  const auto bytes = encode_mrg(sample_mrg(), true);
  for (std::size_t n = 0; n < bytes.size(); n += 7)
    expect_rejected(std::vector<std::byte>(bytes.begin(), bytes.begin() + n), "truncated to " + std::to_string(n));
  expect_rejected(std::vector<std::byte>(bytes.begin(), bytes.end() - 1), "last byte missing");
}

TEST(MrgBinary, RejectsFlippedBytes) {
  const auto bytes = encode_mrg(sample_mrg(), true);
  for (std::size_t at = 0; at < bytes.size(); at += 5) {
    auto bad = bytes;
    bad[at] ^= std::byte{0x5A};
    expect_rejected(bad, "byte " + std::to_string(at) + " flipped");
  }
}

TEST(MrgBinary, RejectsBadHeaderFields) {
  const auto good = encode_mrg(sample_mrg(), true);
  auto bad = good;
  bad[0] = std::byte{'X'};
  expect_rejected(bad, "wrong magic");
  for (bool crc : {false, true}) {
    bad = good;
    put_u32(bad, off_version, 6);
    if (crc) fix_crc(bad);
    expect_rejected(bad, "version 6");
  }
  for (double d : {-0.5, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    bad = good;
    put_u64(bad, off_denoise, std::bit_cast<std::uint64_t>(d));
    fix_crc(bad);
    expect_rejected(bad, "denoise " + std::to_string(d));
  }
  bad = good;
  put_u32(bad, off_flags, 0x3);
  fix_crc(bad);
  expect_rejected(bad, "unknown flag");
  for (std::uint32_t r : {0u, max_rnum + 1, 0xFFFFFFFFu}) {
    bad = good;
    put_u32(bad, off_rnum, r);
    fix_crc(bad);
    expect_rejected(bad, "rnum " + std::to_string(r));
  }
  bad = good;
  bad[off_resample] = std::byte{2};
  fix_crc(bad);
  expect_rejected(bad, "boolean 2");
  bad = good;
  bad.push_back(std::byte{0});
  fix_crc(bad);
  expect_rejected(bad, "trailing byte");
}

TEST(MrgBinary, RejectsCountsTooLarge) {
  const Mrg mrg = sample_mrg();
  const auto good = encode_mrg(mrg, true);
  for (std::uint32_t n : {0xFFFFFFFFu, 0x10000000u, static_cast<std::uint32_t>(mrg.nodes.size() + 1)}) {
    auto bad = good;
    put_u32(bad, off_node_count, n);
    fix_crc(bad);
    expect_rejected(bad, "node count " + std::to_string(n));
    bad = good;
    put_u32(bad, off_edge_count(mrg), n);
    fix_crc(bad);
    expect_rejected(bad, "edge count " + std::to_string(n));
  }
}

TEST(MrgBinary, RejectsIndicesOutOfRange) {
  const Mrg mrg = sample_mrg();
  const auto good = encode_mrg(mrg, true);
  const auto n = static_cast<std::uint32_t>(mrg.nodes.size());
  auto patch = [&](std::size_t at, std::uint32_t v, const std::string& why) {
    auto bad = good;
    put_u32(bad, at, v);
    fix_crc(bad);
    expect_rejected(bad, why);
  };
  patch(off_edge_count(mrg) + 4, n + 5, "edge lower id");
  patch(off_edge_count(mrg) + 8, n, "edge upper id");
  patch(off_edge_count(mrg) + 4 + 8 * mrg.edges.size() + 4, 0xFFFFFFFEu, "cross edge id");
  const std::size_t last_node = off_nodes + node_size * (n - 1);
  patch(last_node + 4, n + 1, "parent id");
  patch(last_node + 4, 0xFFFFFFFFu, "missing parent");
  patch(last_node, 1u << (rnum - 1), "range beyond the level");
  patch(off_levels + 4, n + 1, "level offset");
  auto bad = good;
  put_u64(bad, last_node + 8, std::bit_cast<std::uint64_t>(std::numeric_limits<double>::quiet_NaN()));
  fix_crc(bad);
  expect_rejected(bad, "NaN attribute");
  bad = good;
  put_u64(bad, last_node + 8, std::bit_cast<std::uint64_t>(-1.0));
  fix_crc(bad);
  expect_rejected(bad, "negative attribute");
  // Part triangles come last: make one entry repeat its predecessor.
  bad = good;
  put_u32(bad, bad.size() - 8, mrg.part_triangles[mrg.part_triangles.size() - 2]);
  fix_crc(bad);
  expect_rejected(bad, "part triangles not increasing");
}

// ---- JSON ---------------------------------------------------------------------

void expect_json_rejected(const std::string& text, const std::string& why) {
  try {
    mrg_from_json(text, "bad.json");
    ADD_FAILURE() << "accepted: " << why;
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("bad.json: ", 0), 0u) << e.what();
  }
}

void replace_once(std::string& s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  s.replace(at, from.size(), to);
}

TEST(MrgJson, RoundTripIsBitExact) {
  const Mrg mrg = sample_mrg();
  for (bool parts : {true, false})
    for (int indent : {-1, 2}) expect_identical(mrg, mrg_from_json(mrg_to_json(mrg, parts, indent)), parts);
  const std::string text = mrg_to_json(mrg, false);
  EXPECT_EQ(text.rfind("{\"format\":\"topomatch-mrg\",\"version\":5,", 0), 0u) << text.substr(0, 60);
  EXPECT_NE(text.find("\"area_bins\":0},\"attributes\":[\"a\",\"l\"],\"stats\""), std::string::npos) << text;
  EXPECT_EQ(text.find("\"parts\""), std::string::npos);
  EXPECT_NE(text.find("\"shortcut_edges\":true,\"denoise\":0.30000000000000004,\"area_bins\":0}"), std::string::npos)
      << text;
}

TEST(MrgJson, ReadsVersion1WithDenoiseOff) {
  Mrg mrg = sample_mrg();
  std::string text = mrg_to_json(mrg, true);
  replace_once(text, "\"version\":5", "\"version\":1");
  replace_once(text, ",\"denoise\":0.30000000000000004,\"area_bins\":0", "");
  const Mrg read = mrg_from_json(text, "old.json");
  EXPECT_EQ(read.params.denoise, 0.0);
  mrg.params.denoise = 0;
  expect_identical(mrg, read, true);
  // Version 2 requires the field, version 3 area_bins too.
  replace_once(text, "\"version\":1", "\"version\":2");
  expect_json_rejected(text, "version 2 without denoise");
  replace_once(text, "\"version\":2", "\"version\":3");
  replace_once(text, "\"shortcut_edges\":true", "\"shortcut_edges\":true,\"denoise\":0");
  expect_json_rejected(text, "version 3 without area_bins");
}

TEST(MrgJson, ReadsVersion3AsMu) {
  const Mrg mrg = sample_mrg();
  std::string text = mrg_to_json(mrg, true);
  replace_once(text, "\"version\":5", "\"version\":3");
  replace_once(text, "\"attributes\":[\"a\",\"l\"],", "");
  const Mrg read = mrg_from_json(text, "v3.json");
  expect_identical(mrg, read, true);
  EXPECT_EQ(read.params.scalar_function, ScalarFunction::mu);
  // Version 4 requires the attribute set.
  replace_once(text, "\"version\":3", "\"version\":4");
  expect_json_rejected(text, "version 4 without attributes");
}

TEST(MrgJson, RefusesUnknownScalarFunction) {
  std::string text = mrg_to_json(sample_mrg(), false);
  replace_once(text, "\"area_bins\":0}", "\"area_bins\":0,\"scalar_function\":\"density\",\"height_axis\":[0,0,1]}");
  try {
    mrg_from_json(text, "future.json");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "future.json: params.scalar_function: scalar function \"density\": not mu or height");
  }
}

TEST(MrgJson, RejectsCorruptDocuments) {
  const std::string good = mrg_to_json(sample_mrg(), true);
  for (std::size_t n = 0; n < good.size(); n += good.size() / 17 + 1)
    expect_json_rejected(good.substr(0, n), "truncated");
  const std::vector<std::pair<std::string, std::string>> edits = {
      {"\"format\":\"topomatch-mrg\"", "\"format\":\"something-else\""},
      {"\"version\":5", "\"version\":6"},
      {"\"version\":5", "\"version\":0"},
      {"\"version\":5", "\"version\":\"5\""},
      {"\"attributes\":[\"a\",\"l\"]", "\"attributes\":[\"a\",\"l\",\"colour\"]"},
      {"\"attributes\":[\"a\",\"l\"]", "\"attributes\":[\"a\",\"l\",\"bins\"]"},
      {"\"attributes\":[\"a\",\"l\"]", "\"attributes\":[\"a\"]"},
      {"\"attributes\":[\"a\",\"l\"]", "\"attributes\":\"a,l\""},
      {"\"area_bins\":0}", "\"area_bins\":0,\"scalar_function\":\"density\"}"},
      {"\"area_bins\":0}", "\"area_bins\":0,\"scalar_function\":2}"},
      {"\"area_bins\":0}", "\"area_bins\":0,\"scalar_function\":\"height\"}"},
      {"\"area_bins\":0}", "\"area_bins\":0,\"height_axis\":[1,0,0]}"},
      {"\"area_bins\":0}", "\"area_bins\":0,\"scalar_function\":\"height\",\"height_axis\":[1,0]}"},
      {"\"area_bins\":0}", "\"area_bins\":0,\"scalar_function\":\"height\",\"height_axis\":[2,0,0]}"},
      {"\"area_bins\":0", "\"area_bins\":33"},
      {"\"denoise\":0.30000000000000004", "\"denoise\":-0.3"},
      {"\"denoise\":0.30000000000000004", "\"denoise\":\"0.3\""},
      {"\"rnum\":5", "\"rnum\":-5"},
      {"\"rnum\":5", "\"rnum\":4"},
      {"\"rnum\":5", "\"rnum\":99999999999"},
      {"\"vertices\":", "\"vertices\":-"},
      {"\"levels\":", "\"levelz\":"},
      {"\"id\":0,", "\"id\":1,"},
      {"\"range\":0,", "\"range\":\"zero\","},
      {"\"parent\":null", "\"parent\":0"},
      {"\"edges\":[[", "\"edges\":[[100000,"},
      {"\"edges\":[[", "\"edges\":[[1.5,"},
      {"\"cross_edges\":[[", "\"cross_edges\":[[7,7],["},
      {"\"part_offsets\":[0", "\"part_offsets\":[1"},
      {"\"vertex_mu_n\":[", "\"vertex_mu_n\":[2.0,"},
      {"\"resample\":false", "\"resample\":0"},
  };
  for (const auto& [from, to] : edits) {
    std::string bad = good;
    replace_once(bad, from, to);
    expect_json_rejected(bad, from + " -> " + to);
  }
  expect_json_rejected("[]", "array");
  expect_json_rejected("{}", "empty object");
  expect_json_rejected("", "empty");
  expect_json_rejected("{\"format\":\"topomatch-mrg\",\"version\":1,\"params\":{\"rnum\":1}}", "incomplete");
}

// ---- files --------------------------------------------------------------------

TEST(MrgFile, SaveAndLoadByExtension) {
  const Mrg mrg = sample_mrg();
  const auto dir = testing::scratch_dir();
  for (const char* name : {"g.tmrg", "g.json", "G.JSON", "g"}) {
    const auto path = dir / name;
    save_mrg(path, mrg);
    EXPECT_TRUE(looks_like_mrg_file(path)) << name;
    expect_identical(mrg, load_mrg(path), true);
    EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp"));
    std::ifstream in(path, std::ios::binary);
    const char first = static_cast<char>(in.get());
    EXPECT_EQ(first == '{', std::string(name).find("json") != std::string::npos ||
                                std::string(name).find("JSON") != std::string::npos)
        << name;
  }
  save_mrg(dir / "bare.tmrg", mrg, false);
  EXPECT_FALSE(load_mrg(dir / "bare.tmrg").has_parts());
}

TEST(MrgFile, RecognisesOnlyMrgFiles) {
  const auto dir = testing::scratch_dir();
  auto write = [&](const char* name, const std::string& text) {
    std::ofstream(dir / name, std::ios::binary) << text;
    return dir / name;
  };
  EXPECT_FALSE(looks_like_mrg_file(dir / "missing.tmrg"));
  EXPECT_FALSE(looks_like_mrg_file(dir));
  EXPECT_FALSE(looks_like_mrg_file(write("empty", "")));
  EXPECT_FALSE(looks_like_mrg_file(write("mesh.off", "OFF\n3 1 0\n")));
  EXPECT_FALSE(looks_like_mrg_file(write("other.json", "{\"format\": \"gltf\"}")));
  EXPECT_TRUE(looks_like_mrg_file(write("spaced.json", " {\n \"format\" : \"topomatch-mrg\", \"version\": 1}")));
  for (const char* name : {"missing.tmrg", "empty", "mesh.off", "other.json", "spaced.json"}) {
    try {
      load_mrg(dir / name);
      ADD_FAILURE() << "loaded " << name;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
}

// ---- validate_mrg ----------------------------------------------------------------

TEST(ValidateMrg, RejectsEachBrokenInvariant) {
  const Mrg good = sample_mrg();
  validate_mrg(good);
  const std::uint32_t finest = good.level_begin(rnum - 1);
  const std::vector<std::pair<std::string, std::function<void(Mrg&)>>> breaks = {
      {"rnum", [](Mrg& m) { m.params.rnum = 4; }},
      {"level offsets", [](Mrg& m) { m.level_offsets[2] = m.level_offsets[1]; }},
      {"node level", [](Mrg& m) { m.nodes[1].level = 0; }},
      {"range order", [&](Mrg& m) { std::swap(m.nodes[finest].range, m.nodes[finest + 2].range); }},
      {"parent range", [&](Mrg& m) { m.nodes[finest].parent = NodeId(m.level_end(rnum - 2) - 1); }},
      {"child offsets", [](Mrg& m) { m.child_offsets[1] += 1; }},
      {"child order", [](Mrg& m) { std::swap(m.children[0], m.children[1]); }},
      {"edge levels", [&](Mrg& m) { m.edges.back().upper = NodeId(0); }},
      {"edge ranges", [&](Mrg& m) { m.edges.back().lower = m.edges.back().upper; }},
      {"edge order", [](Mrg& m) { std::swap(m.edges.front(), m.edges.back()); }},
      {"duplicate edge", [](Mrg& m) { m.edges.insert(m.edges.begin(), m.edges.front()); }},
      {"missing finest edge", [](Mrg& m) { m.edges.pop_back(); }},
      {"missing coarse edge", [](Mrg& m) { m.edges.erase(m.edges.begin()); }},
      {"missing cross edge", [](Mrg& m) { m.cross_edges.pop_back(); }},
      {"cross edge levels", [](Mrg& m) { m.cross_edges.front().upper = NodeId(0); }},
      {"negative area", [](Mrg& m) { m.nodes[3].area = -1; }},
      {"infinite a", [](Mrg& m) { m.nodes[3].attr.a = std::numeric_limits<double>::infinity(); }},
      {"mu outside range", [&](Mrg& m) { m.nodes[finest].mu_max = 0.9; }},
      {"not a sum", [](Mrg& m) { m.nodes[0].attr.l *= 1.01; }},
      {"level sum", [&](Mrg& m) { m.nodes[finest].attr.a += 0.01; }},
      {"part offsets", [](Mrg& m) { m.part_offsets.pop_back(); }},
      {"part order", [](Mrg& m) { std::swap(m.part_triangles[0], m.part_triangles[1]); }},
      {"parts without mu", [](Mrg& m) { m.vertex_mu_n.clear(); }},
      {"mu without parts",
       [](Mrg& m) {
         m.part_offsets.clear();
         m.part_triangles.clear();
       }},
  };
  for (const auto& [name, mutate] : breaks) {
    Mrg bad = good;
    mutate(bad);
    try {
      validate_mrg(bad, "broken");
      ADD_FAILURE() << "accepted: " << name;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("broken: ", 0), 0u) << e.what();
    }
  }
}

}  // namespace
}  // namespace topomatch
