// Corresponding parts on the input meshes (api/parts.h), the files of
// --parts-out and settings keyed by JSON names (api/json.h).

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "api/json.h"
#include "api/parts.h"
#include "common/error.h"
#include "mesh/generate.h"
#include "mesh/io.h"
#include "testing/testing.h"

namespace fs = std::filesystem;

namespace topomatch {
namespace {

PipelineOptions options(bool resample) {
  PipelineOptions o;
  o.rnum = 5;
  o.resample = resample;
  return o;
}

// The rule of input_parts for a vertex, written out again: the part with the
// most incident area (ties to the smaller id, -1 last).
std::int32_t vertex_rule(const TriMesh& mesh, const std::vector<std::int32_t>& parts, std::uint32_t v) {
  std::map<std::int32_t, double> area;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t)
    for (std::uint32_t c : mesh.triangles[t])
      if (c == v) area[parts[t]] += triangle_area(mesh, t);
  std::int32_t best = -1;
  double best_area = -1;
  for (const auto& [p, a] : area)  // increasing id; -1 first, so it wins only by a strictly larger area
    if (a > best_area || (best < 0 && a == best_area)) {
      best = p;
      best_area = a;
    }
  return best;
}

TEST(InputParts, WithoutResamplingFacesKeepTheirIdsAndVerticesFollowTheRule) {
  const TriMesh a = make_limbs(4), b = make_limbs(3);
  const api::PartComparison c = api::compare_parts(a, b, options(false), MatchOptions{});
  ASSERT_EQ(c.a.mesh.triangle_count(), a.triangle_count());  // nothing cleaned away or split
  ASSERT_EQ(c.a.mesh.vertex_count(), a.vertex_count());
  ASSERT_FALSE(c.parts.empty());
  const std::vector<std::int32_t> ids = api::part_ids(c.a.mesh.triangle_count(), c.parts, true);
  const api::InputParts p = api::input_parts(c, true);
  EXPECT_EQ(p.faces, ids);
  ASSERT_EQ(p.vertices.size(), a.vertex_count());
  for (std::uint32_t v = 0; v < a.vertex_count(); v += 7) EXPECT_EQ(p.vertices[v], vertex_rule(a, ids, v)) << v;
}

TEST(InputParts, PartAreasOnTheInputEqualThoseOnTheResampledMesh) {
  // Long thin triangles along the cylinder: resampling splits every one.
  const TriMesh a = make_capped_cylinder(0.25, 3.0, 24), b = make_capped_cylinder(0.3, 2.5, 24);
  const api::PartComparison c = api::compare_parts(a, b, options(true), MatchOptions{});
  ASSERT_GT(c.a.mesh.triangle_count(), 4 * a.triangle_count());
  const std::vector<std::int32_t> ids = api::part_ids(c.a.mesh.triangle_count(), c.parts, true);
  const api::InputParts p = api::input_parts(c, true);
  std::vector<double> on_input(c.parts.size()), on_resampled(c.parts.size());
  for (std::size_t f = 0; f < a.triangle_count(); ++f)
    if (p.faces[f] >= 0) on_input[p.faces[f]] += triangle_area(a, f);
  for (std::size_t t = 0; t < ids.size(); ++t)
    if (ids[t] >= 0) on_resampled[ids[t]] += triangle_area(c.a.mesh, t);
  const double total = surface_area(a);
  for (std::size_t k = 0; k < c.parts.size(); ++k)
    EXPECT_NEAR(on_input[k], on_resampled[k], 0.02 * total) << "part " << k;
}

TEST(InputParts, WeldedRepeatedAndDegenerateElementsTakeTheirCounterpartsParts) {
  const TriMesh clean = make_limbs(2);
  TriMesh messy = clean;
  const auto n = static_cast<std::uint32_t>(clean.vertex_count());
  const Triangle first = clean.triangles[0];
  messy.positions.push_back(clean.positions[first[0]]);       // n: welded into first[0]
  messy.positions.push_back({9, 9, 9});                       // n + 1: unreferenced
  messy.triangles.push_back({n, first[1], first[2]});         // a repeat of triangle 0 through the welded vertex
  messy.triangles.push_back({first[2], first[2], first[1]});  // degenerate
  const TriMesh other = make_limbs(3);
  const api::PartComparison ref = api::compare_parts(clean, other, options(false), MatchOptions{});
  const api::PartComparison c = api::compare_parts(messy, other, options(false), MatchOptions{});
  EXPECT_EQ(c.match.similarity, ref.match.similarity);  // cleaning gives back the clean mesh
  const api::InputParts p = api::input_parts(c, true), q = api::input_parts(ref, true);
  ASSERT_EQ(p.faces.size(), clean.triangle_count() + 2);
  EXPECT_EQ(std::vector<std::int32_t>(p.faces.begin(), p.faces.end() - 2), q.faces);
  EXPECT_EQ(p.faces[clean.triangle_count()], q.faces[0]);
  EXPECT_EQ(p.faces[clean.triangle_count() + 1], q.vertices[first[2]]);
  EXPECT_EQ(p.vertices[n], q.vertices[first[0]]);
  EXPECT_EQ(p.vertices[n + 1], -1);
}

TEST(InputParts, AModelBuiltWithoutPartsIsRefused) {
  PipelineOptions o = options(false);
  o.keep_parts = false;
  const TriMesh mesh = make_limbs(2);
  const PipelineResult built = build_mrg_from_mesh(mesh, o);
  const std::vector<std::int32_t> ids(built.mesh.triangle_count(), 0);
  EXPECT_THROW(api::input_parts(mesh, built, ids), InputError);
  EXPECT_THROW(api::input_parts(mesh, build_mrg_from_mesh(mesh, options(false)), std::vector<std::int32_t>(3, 0)),
               InputError);
}

std::string read_all(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The face part ids of a labeled PLY from encode_labeled_ply.
std::vector<std::int32_t> ply_face_labels(const std::string& ply, std::size_t vertices, std::size_t faces) {
  const std::size_t body = ply.find("end_header\n") + 11;
  std::vector<std::int32_t> out;
  const std::size_t face_start = body + vertices * (24 + 3 + 4);
  for (std::size_t f = 0; f < faces; ++f) {
    std::int32_t id;
    std::memcpy(&id, ply.data() + face_start + f * (1 + 12 + 3 + 4) + 16, 4);
    out.push_back(id);
  }
  return out;
}

TEST(PartsOut, WritesBothMeshesWithTheirPartsAndATable) {
  const fs::path dir = testing::scratch_dir() / "parts";
  const TriMesh a = make_limbs(4), b = make_limbs(3);
  const api::PartComparison c = api::compare_parts(a, b, options(true), MatchOptions{});
  const auto written = api::write_parts(c, "four", "three", {dir, api::PartsFormat::ply});
  ASSERT_EQ(written.size(), 3u);
  EXPECT_EQ(written[0], dir / "four.parts.ply");
  const TriMesh back = load_mesh(written[0]);
  EXPECT_EQ(back.positions, a.positions);
  EXPECT_EQ(back.triangles, a.triangles);
  EXPECT_EQ(ply_face_labels(read_all(written[0]), a.vertex_count(), a.triangle_count()),
            api::input_parts(c, true).faces);
  std::istringstream table(read_all(dir / "parts.tsv"));
  std::string line;
  std::size_t rows = 0;
  while (std::getline(table, line)) ++rows;
  EXPECT_EQ(rows, c.parts.size() + 1);
  // Same names: the second file is told apart.
  EXPECT_EQ(api::write_parts(c, "x", "x", {dir, api::PartsFormat::ply})[1], dir / "x-b.parts.ply");
  EXPECT_THROW(api::write_parts(c, "../x", "y", {dir, api::PartsFormat::ply}), InputError);
  EXPECT_THROW(api::write_parts(c, "x", "", {dir, api::PartsFormat::ply}), InputError);
}

TEST(PartsOut, GlbHasOneMeshPerPartWithColours) {
  const fs::path dir = testing::scratch_dir() / "glb";
  const api::PartComparison c = api::compare_parts(make_limbs(2), make_limbs(2), options(false), MatchOptions{});
  const auto written = api::write_parts(c, "a", "b", {dir, api::PartsFormat::glb});
  const std::string glb = read_all(written[0]);
  ASSERT_GT(glb.size(), 20u);
  EXPECT_EQ(glb.substr(0, 4), "glTF");
  EXPECT_NE(glb.find("\"part_0\""), std::string::npos);
  EXPECT_NE(glb.find("COLOR_0"), std::string::npos);
  EXPECT_EQ(glb.find("part_none"), std::string::npos);  // a shape with itself: every face matched
}

TEST(PartsOut, RefusesMrgFilesAndUnknownFormats) {
  const fs::path dir = testing::scratch_dir();
  EXPECT_THROW(api::compare_parts(dir / "a.tmrg", dir / "b.tmrg"), InputError);
  EXPECT_THROW(api::parse_parts_format("obj"), InputError);
}

TEST(Settings, OverridePresetValuesByJsonName) {
  const Configuration d = api::configuration_from_json(nlohmann::json::object());
  EXPECT_EQ(d.preset, "topomatch");
  EXPECT_EQ(d.pipeline.area_bins, preset_configuration("topomatch").pipeline.area_bins);
  const Configuration c = api::configuration_from_json(
      {{"preset", "paper"}, {"rnum", 5}, {"resample", false}, {"w", 0.25}, {"label_rule", "one_step"}});
  EXPECT_EQ(c.preset, "paper");
  EXPECT_EQ(c.pipeline.rnum, 5u);
  EXPECT_FALSE(c.pipeline.resample);
  EXPECT_EQ(c.match.w, 0.25);
  EXPECT_EQ(c.match.label_rule, LabelRule::one_step);
  EXPECT_EQ(c.pipeline.area_bins, 0u);
}

TEST(Settings, SettingsJsonGivesTheConfigurationBack) {
  for (const nlohmann::json& given : {nlohmann::json::object(), nlohmann::json{{"preset", "paper"},
                                                                               {"rnum", 6},
                                                                               {"denoise", 0.3},
                                                                               {"resample", false},
                                                                               {"scalar_function", "height"},
                                                                               {"height_axis", "y"},
                                                                               {"w", 0.3},
                                                                               {"max_resampled_vertices", 1000},
                                                                               {"label_rule", "one_step"},
                                                                               {"drift_wide_from", 3},
                                                                               {"drift_either_edge", true}}}) {
    const Configuration c = api::configuration_from_json(given);
    const nlohmann::json settings = api::settings_json(c);
    const Configuration back = api::configuration_from_json(settings);
    EXPECT_EQ(back.preset, c.preset) << settings;
    EXPECT_EQ(static_cast<const MrgParams&>(back.pipeline), static_cast<const MrgParams&>(c.pipeline)) << settings;
    EXPECT_EQ(back.pipeline.max_resampled_vertices, c.pipeline.max_resampled_vertices);
    EXPECT_EQ(match_options_to_json(back.match), match_options_to_json(c.match)) << settings;
  }
}

TEST(Settings, RefuseUnknownKeysWrongTypesAndRanges) {
  auto message = [](const nlohmann::json& j) {
    try {
      api::configuration_from_json(j);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message({{"rnun", 5}}).find("unknown setting 'rnun' (known: preset, rnum,"), std::string::npos);
  EXPECT_NE(message({{"rnum", 17}}).find("rnum must be an integer in [1, 16]"), std::string::npos);
  EXPECT_NE(message({{"drift_wide_from", 17}}).find("drift_wide_from must be an integer in [0, 16]"),
            std::string::npos);
  EXPECT_NE(message({{"rnum", 2.5}}).find("rnum must be an integer"), std::string::npos);
  EXPECT_NE(message({{"resample", 1}}).find("resample must be true or false"), std::string::npos);
  EXPECT_NE(message({{"w", 1.5}}).find("w must be a number in [0, 1]"), std::string::npos);
  EXPECT_NE(message({{"preset", "best"}}).find("unknown preset 'best'"), std::string::npos);
  EXPECT_NE(message({{"label_rule", "all"}}).find("unknown label rule"), std::string::npos);
}

}  // namespace
}  // namespace topomatch
