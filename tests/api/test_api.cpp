// The public API (api/api.h): the same answers from files, arrays and MRGs;
// the render command's parsers and layout helpers.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <type_traits>

#include "api/api.h"
#include "api/json.h"
#include "common/error.h"
#include "db/query.h"
#include "mesh/generate.h"
#include "mesh/io.h"
#include "reeb/mrg_io.h"
#include "reeb/params.h"
#include "testing/testing.h"

namespace fs = std::filesystem;

namespace topomatch {
namespace {

void write_text(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

PipelineOptions small() {
  PipelineOptions o;
  o.rnum = 4;
  o.resample_factor = 1.0;
  return o;
}

TEST(Api, ArraysGiveTheSameMrgAsTheMeshFile) {
  const fs::path dir = testing::scratch_dir();
  const TriMesh torus = make_torus(1.0, 0.4, 32, 12);
  save_mesh(dir / "torus.off", torus);
  std::vector<double> xyz;
  for (const Vec3& p : load_mesh(dir / "torus.off").positions) xyz.insert(xyz.end(), p.begin(), p.end());
  std::vector<std::uint32_t> tris;
  for (const Triangle& t : torus.triangles) tris.insert(tris.end(), t.begin(), t.end());
  const Mrg from_file = api::build_model(dir / "torus.off", small()).mrg;
  const Mrg from_arrays = api::build_model(xyz, tris, small()).mrg;
  EXPECT_EQ(encode_mrg(from_file), encode_mrg(from_arrays));
  EXPECT_DOUBLE_EQ(api::compare(from_file, from_arrays).similarity, 1.0);
}

TEST(Api, ArraysAreChecked) {
  const std::vector<double> xyz{0, 0, 0, 1, 0, 0, 0, 1, 0};
  EXPECT_THROW(api::build_model(std::span(xyz).first(8), std::vector<std::uint32_t>{0, 1, 2}), InputError);
  EXPECT_THROW(api::build_model(xyz, std::vector<std::uint32_t>{0, 1, 3}), InputError);
  EXPECT_THROW(api::build_model(xyz, std::vector<std::uint32_t>{0, 1}), InputError);
}

TEST(Api, ModelInfoCountsTheCycleOfATorus) {
  const fs::path dir = testing::scratch_dir();
  save_mesh(dir / "torus.off", make_torus(1.0, 0.4, 48, 16));
  const api::ModelInfo info = api::model_info((dir / "torus.off").string());
  ASSERT_EQ(info.levels.size(), 7u);
  EXPECT_EQ(info.levels[0].nodes, 1u);
  EXPECT_EQ(info.levels[0].cycle_rank(), 0u);
  EXPECT_EQ(info.levels[6].cycle_rank(), 1u);
  const nlohmann::json j = api::info_json("torus", info);
  EXPECT_EQ(j["levels"][6]["cycle_rank"], 1);
  EXPECT_EQ(j["params"]["rnum"], 7);
  EXPECT_TRUE(j["time_ms"].contains("total"));
}

TEST(Api, CompareAllIsSymmetricWithUnitDiagonal) {
  const std::vector<Mrg> mrgs{build_mrg_from_mesh(make_icosphere(3), small()).mrg,
                              build_mrg_from_mesh(make_torus(1.0, 0.4, 32, 12), small()).mrg,
                              build_mrg_from_mesh(make_capped_cylinder(0.3, 2.0, 24), small()).mrg};
  const SimilarityMatrix m = api::compare_all(mrgs, {"sphere", "torus", "cylinder"});
  ASSERT_EQ(m.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(m.at(i, i), 1.0);
    for (std::size_t j = 0; j < 3; ++j) {
      EXPECT_EQ(m.at(i, j), m.at(j, i));
      EXPECT_EQ(m.at(i, j), api::compare(mrgs[i], mrgs[j]).similarity);
    }
  }
  EXPECT_THROW(api::compare_all(mrgs, {"a", "b"}), InputError);
}

TEST(Api, ComparePartsOfAShapeWithItselfMatchesEveryPart) {
  const fs::path dir = testing::scratch_dir();
  save_mesh(dir / "torus.off", make_torus(1.0, 0.4, 32, 12));
  const api::PartComparison c = api::compare_parts(dir / "torus.off", dir / "torus.off", small());
  EXPECT_DOUBLE_EQ(c.match.similarity, 1.0);
  ASSERT_FALSE(c.parts.empty());
  const std::vector<std::int32_t> ids = api::part_ids(c.a.mesh.triangle_count(), c.parts, true);
  for (std::int32_t id : ids) EXPECT_GE(id, 0);
}

TEST(Api, ResultListsSkipCommentsAndStopAtK) {
  const fs::path dir = testing::scratch_dir();
  write_text(dir / "list.tsv", "# results\na.off\t0.5\r\n\nb.off\t0.25\nc.off\t0.125\n");
  const auto rows = api::read_result_list(dir / "list.tsv", 2);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0], (std::pair<std::string, double>("a.off", 0.5)));
  EXPECT_EQ(rows[1], (std::pair<std::string, double>("b.off", 0.25)));
  write_text(dir / "bad.tsv", "a.off 0.5\n");
  EXPECT_THROW(api::read_result_list(dir / "bad.tsv", 5), InputError);
  write_text(dir / "bad2.tsv", "a.off\t0.5x\n");
  EXPECT_THROW(api::read_result_list(dir / "bad2.tsv", 5), InputError);
  EXPECT_THROW(api::read_result_list(dir / "missing.tsv", 5), InputError);
}

TEST(Api, PrCurvesReadBothJsonFormsAndTsv) {
  const fs::path dir = testing::scratch_dir();
  write_text(dir / "a.json", R"({"descriptor": "mrg", "pr": {"recall": [0.5, 1], "precision": [1, 0.5]}})");
  write_text(dir / "b.json", R"({"pr": [{"recall": 0.5, "precision": 0.75}]})");
  write_text(dir / "c.tsv", "recall\tprecision\n0.5\t0.25\n");
  const PrCurve a = api::read_pr_curve(dir / "a.json");
  EXPECT_EQ(a.label, "a (mrg)");
  ASSERT_EQ(a.points.size(), 2u);
  EXPECT_EQ(a.points[1], std::make_pair(1.0, 0.5));
  EXPECT_EQ(api::read_pr_curve(dir / "b.json").points, (std::vector<std::pair<double, double>>{{0.5, 0.75}}));
  EXPECT_EQ(api::read_pr_curve(dir / "c.tsv").points, (std::vector<std::pair<double, double>>{{0.5, 0.25}}));
  write_text(dir / "d.json", R"({"pr": {"recall": [0.5], "precision": []}})");
  EXPECT_THROW(api::read_pr_curve(dir / "d.json"), InputError);
  write_text(dir / "e.json", R"({"other": 1})");
  EXPECT_THROW(api::read_pr_curve(dir / "e.json"), InputError);
}

TEST(Api, PrCurvesAreLabelledByTheRecordedConfiguration) {
  const fs::path dir = testing::scratch_dir();
  nlohmann::json paper = {{"descriptor", "mrg"}, {"pr", {{"recall", {1}}, {"precision", {1}}}}};
  paper["made_with"] = api::provenance_json(preset_configuration("paper"));
  write_text(dir / "paper.json", paper.dump());
  EXPECT_EQ(api::read_pr_curve(dir / "paper.json").label, "paper (mrg, paper)");
  nlohmann::json tuned = paper;
  tuned["made_with"]["match"]["w"] = 0.25;
  write_text(dir / "tuned.json", tuned.dump());
  EXPECT_EQ(api::read_pr_curve(dir / "tuned.json").label, "tuned (mrg, paper + flags)");
}

TEST(Api, LargestThumbnailFitsAndTheNextDoesNot) {
  SheetOptions s;
  s.columns = 3;
  s.view.width = 900;
  s.view.height = 500;
  const int t = api::largest_thumbnail(7, s);
  auto fits = [&](int thumb) {
    SheetOptions o = s;
    o.thumbnail_size = thumb;
    const auto [w, h] = sheet_size(7, o);
    return w <= s.view.width && h <= s.view.height;
  };
  EXPECT_TRUE(fits(t));
  EXPECT_FALSE(fits(t + 1));
  s.view.width = s.view.height = 20;
  EXPECT_THROW(api::largest_thumbnail(7, s), InputError);
}

TEST(Api, OrderByClassPutsClassesInClaOrderAndUnclassifiedLast) {
  SimilarityMatrix m;
  m.names = {"z", "b", "a", "c"};
  m.values.resize(16);
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t j = 0; j < 4; ++j) m.at(i, j) = double(10 * i + j);
  Classification cla;
  cla.classes.push_back({"second", "", {"c", "b"}});
  cla.classes.push_back({"first", "", {"z"}});
  const api::ClassOrderedMatrix o = api::order_by_class(m, &cla);
  EXPECT_EQ(o.names, (std::vector<std::string>{"c", "b", "z", "a"}));
  EXPECT_EQ(o.classes, (std::vector<std::string>{"second", "second", "first", "(unclassified)"}));
  EXPECT_EQ(o.values[0][1], m.at(3, 1));
  const api::ClassOrderedMatrix plain = api::order_by_class(m, nullptr);
  EXPECT_EQ(plain.names, (std::vector<std::string>{"a", "b", "c", "z"}));
  EXPECT_TRUE(plain.classes.empty());
}

TEST(Api, SearchingByFileByMrgAndByMeshAgree) {
  const fs::path dir = testing::scratch_dir();
  save_mesh(dir / "sphere.off", make_icosphere(3));
  save_mesh(dir / "torus.off", make_torus(1.0, 0.4, 32, 12));
  save_mesh(dir / "cylinder.off", make_capped_cylinder(0.3, 2.0, 24));
  IndexOptions index;
  index.pipeline = small();
  const IndexSummary s = api::index_database(dir / "t.db", {dir}, index);
  ASSERT_EQ(s.indexed, 3u);
  api::DatabaseSearchOptions o;
  o.database = dir / "t.db";
  o.search.k = 3;
  const api::DatabaseSearch by_file = api::search_database((dir / "torus.off").string(), o);
  const api::DatabaseSearch by_name = api::search_database("torus", o);
  const api::DatabaseSearch by_mesh = api::search_database(load_mesh(dir / "torus.off"), o);
  const api::DatabaseSearch by_mrg = api::search_database(api::build_model(dir / "torus.off", small()).mrg, o);
  ASSERT_EQ(by_file.result.hits.size(), 3u);
  EXPECT_EQ(by_file.entry(by_file.result.hits[0]).name, "torus");
  for (const api::DatabaseSearch* other : {&by_name, &by_mesh, &by_mrg}) {
    ASSERT_EQ(other->result.hits.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_EQ(other->entry(other->result.hits[i]).name, by_file.entry(by_file.result.hits[i]).name);
      EXPECT_EQ(other->result.hits[i].similarity, by_file.result.hits[i].similarity);
    }
  }
  PipelineOptions other = small();
  other.rnum = 5;
  EXPECT_THROW(api::search_database(api::build_model(dir / "torus.off", other).mrg, o), InputError);
  const nlohmann::json j = api::search_json("torus", o, by_name);
  EXPECT_EQ(j["results"][0]["name"], "torus");
  EXPECT_EQ(j["models"], 3);
  EXPECT_EQ(j["exact"], true);
  // The cold search (sums, then the candidates' packed MRGs from the index
  // table) gives what a search over the resident entries gives.
  const Database db = Database::open(dir / "t.db");
  const std::vector<Entry> resident = db.load_entries(Descriptor::mrg);
  const Query q = resolve_query("torus", resident, Descriptor::mrg, db.params());
  const SearchResult warm = search(q, resident, Descriptor::mrg, o.search);
  ASSERT_EQ(warm.hits.size(), by_name.result.hits.size());
  for (std::size_t i = 0; i < warm.hits.size(); ++i) {
    EXPECT_EQ(resident[warm.hits[i].entry].name, by_name.entry(by_name.result.hits[i]).name);
    EXPECT_EQ(warm.hits[i].similarity, by_name.result.hits[i].similarity);
  }
  EXPECT_EQ(warm.comparisons, by_name.result.comparisons);
}

TEST(Api, EvaluationNeedsExactlyOneSource) {
  api::EvaluationOptions o;
  o.classes = "x.cla";
  EXPECT_THROW(api::evaluate_retrieval(o), InputError);
  o.matrix = "m.tsv";
  o.database = "d.db";
  EXPECT_THROW(api::evaluate_retrieval(o), InputError);
}

TEST(Api, ParameterTableCoversEveryMrgParam) {
  // Every field of MrgParams has a row, and the defaults lie in their ranges.
  std::size_t rows = 0;
  const MrgParams defaults;
  std::size_t text_rows = 0;
  for_each_param(defaults, [&](const ParamSpec& spec, const auto& field) {
    ++rows;
    EXPECT_FALSE(spec.flag.empty());
    EXPECT_FALSE(spec.json.empty());
    using T = std::decay_t<decltype(field)>;
    if constexpr (is_text_param<T>) {
      ++text_rows;
      T parsed{};
      param_from_text(param_to_text(field), parsed);  // the text form of the default reads back
      EXPECT_TRUE(parsed == field) << spec.json;
    } else {
      EXPECT_GE(static_cast<double>(field), spec.min) << spec.json;
      EXPECT_LE(static_cast<double>(field), spec.max) << spec.json;
    }
  });
  EXPECT_EQ(rows, 10u);
  EXPECT_EQ(text_rows, 2u);
  // The scalar function and its axis are written only when it is not mu,
  // fill_holes only when it is not 0 (off, the paper's pipeline).
  EXPECT_EQ(mrg_params_to_json(defaults).size(), rows - text_rows - 1);
  MrgParams filled = defaults;
  filled.fill_holes = 0.05;
  EXPECT_EQ(mrg_params_to_json(filled).size(), rows - text_rows);
  EXPECT_EQ(mrg_params_from_json(mrg_params_to_json(filled), mrg_format_version, "t"), filled);
  MrgParams height = defaults;
  height.scalar_function = ScalarFunction::height;
  EXPECT_EQ(mrg_params_to_json(height).size(), rows - 1);  // fill_holes 0
  EXPECT_EQ(mrg_params_from_json(mrg_params_to_json(height), mrg_format_version, "t"), height);
  EXPECT_EQ(mrg_params_from_json(mrg_params_to_json(defaults), mrg_format_version, "t"), defaults);
  EXPECT_NO_THROW(check_mrg_params(defaults));
  MrgParams bad;
  bad.rnum = max_rnum + 1;
  EXPECT_THROW(check_mrg_params(bad), InputError);
  bad = {};
  bad.denoise = -1;
  EXPECT_THROW(check_mrg_params(bad), InputError);
  bad = {};
  bad.resample = false;
  bad.resample_factor = 0;  // recorded as 0 without resampling: accepted
  EXPECT_NO_THROW(check_mrg_params(bad));
}

}  // namespace
}  // namespace topomatch
