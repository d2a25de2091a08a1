// The whole pipeline (paper sections 3-4) on generated meshes with known answers.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/error.h"
#include "mesh/clean.h"
#include "mesh/generate.h"
#include "mesh/modify.h"
#include "reeb/pipeline.h"

namespace topomatch {
namespace {

// Cycle rank E - V + C of the finest level's Reeb graph.
long finest_cycle_rank(const Mrg& mrg) {
  const std::uint32_t finest = mrg.rnum() - 1;
  const std::uint32_t begin = mrg.level_begin(finest), end = mrg.level_end(finest);
  std::vector<std::uint32_t> root(end - begin);
  for (std::uint32_t i = 0; i < root.size(); ++i) root[i] = i;
  auto find = [&](std::uint32_t x) {
    while (root[x] != x) x = root[x] = root[root[x]];
    return x;
  };
  long edges = 0;
  for (const REdge& e : mrg.edges) {
    if (mrg.node(e.lower).level != finest) continue;
    ++edges;
    root[find(e.lower.value - begin)] = find(e.upper.value - begin);
  }
  long components = 0;
  for (std::uint32_t i = 0; i < root.size(); ++i) components += find(i) == i;
  return edges - static_cast<long>(root.size()) + components;
}

TEST(Pipeline, SphereHasOneNodePerLevel) {
  // Section 6.3: "a sphere has the minimum R-node count 7 (equal to the resolution number)".
  Mrg mrg = build_mrg_from_mesh(make_icosphere(4)).mrg;
  ASSERT_EQ(mrg.rnum(), 7u);
  EXPECT_EQ(mrg.node_count(), 7u);
  for (std::uint32_t level = 0; level < mrg.rnum(); ++level)
    EXPECT_EQ(mrg.level_end(level) - mrg.level_begin(level), 1u) << "level " << level;
}

struct TopologyCase {
  const char* name;
  TriMesh (*make)();
  long cycle_rank;
};

const TopologyCase topology_cases[] = {
    {"sphere", [] { return make_icosphere(4); }, 0},
    {"capped_cylinder", [] { return make_capped_cylinder(0.5, 3.0, 48); }, 0},
    {"torus", [] { return make_torus(1.0, 0.35, 96, 32); }, 1},
    {"genus2", [] { return make_genus_surface(2, 40); }, 2},
    {"genus3", [] { return make_genus_surface(3, 40); }, 3},
    {"limbs4", [] { return make_limbs(4); }, 0},
};

class PipelineTopology : public ::testing::TestWithParam<TopologyCase> {};

TEST_P(PipelineTopology, FinestCycleRankIsTheGenus) {
  const TopologyCase& c = GetParam();
  Mrg mrg = build_mrg_from_mesh(c.make()).mrg;
  validate_mrg(mrg, c.name);
  EXPECT_EQ(finest_cycle_rank(mrg), c.cycle_rank);
}

TEST_P(PipelineTopology, LevelAttributesSumToOneOverRnumAndParentsSumChildren) {
  const TopologyCase& c = GetParam();
  Mrg mrg = build_mrg_from_mesh(c.make()).mrg;
  const double share = 1.0 / mrg.rnum();
  for (std::uint32_t level = 0; level < mrg.rnum(); ++level) {
    double a = 0, l = 0;
    for (std::uint32_t i = mrg.level_begin(level); i < mrg.level_end(level); ++i) {
      a += mrg.nodes[i].attr.a;
      l += mrg.nodes[i].attr.l;
    }
    EXPECT_NEAR(a, share, 1e-12) << "level " << level;
    EXPECT_NEAR(l, share, 1e-12) << "level " << level;
  }
  for (std::uint32_t i = 0; i < mrg.node_count(); ++i) {
    if (mrg.nodes[i].level + 1 == mrg.rnum()) continue;
    Attribute sum;
    for (std::uint32_t k = mrg.child_offsets[i]; k < mrg.child_offsets[i + 1]; ++k)
      sum += mrg.node(mrg.children[k]).attr;
    EXPECT_NEAR(sum.a, mrg.nodes[i].attr.a, 1e-12);
    EXPECT_NEAR(sum.l, mrg.nodes[i].attr.l, 1e-12);
  }
  for (const REdge& e : mrg.edges) {
    const RNode& lo = mrg.node(e.lower);
    const RNode& hi = mrg.node(e.upper);
    EXPECT_EQ(lo.level, hi.level);
    EXPECT_EQ(lo.range + 1, hi.range);
  }
}

INSTANTIATE_TEST_SUITE_P(Generated, PipelineTopology, ::testing::ValuesIn(topology_cases),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

// mu_n at the vertices two tessellations of one surface share.
double max_mu_difference(const TriMesh& coarse, const TriMesh& fine, bool shortcuts) {
  PipelineOptions options;
  options.resample = false;  // keep vertex indices shared between the two meshes
  options.shortcut_edges = shortcuts;
  Mrg a = build_mrg_from_mesh(coarse, options).mrg;
  Mrg b = build_mrg_from_mesh(fine, options).mrg;
  double worst = 0;
  for (std::size_t v = 0; v < coarse.vertex_count(); ++v)
    worst = std::max(worst, std::abs(a.vertex_mu_n[v] - b.vertex_mu_n[v]));
  return worst;
}

TEST(Pipeline, MuAgreesAcrossTessellations) {
  // An ellipsoid at two icosphere resolutions (the coarse vertices are the
  // first vertices of the fine mesh), and a limb figure against its 1-to-4
  // subdivision. Tolerances measured: see docs/design.md.
  TriMesh coarse = make_ellipsoid(2.0, 1.0, 0.7, 3), fine = make_ellipsoid(2.0, 1.0, 0.7, 4);
  double ellipsoid_with = max_mu_difference(coarse, fine, true);
  double ellipsoid_without = max_mu_difference(coarse, fine, false);
  TriMesh limbs = make_limbs(3);
  double limbs_with = max_mu_difference(limbs, subdivide_1to4(limbs), true);
  double limbs_without = max_mu_difference(limbs, subdivide_1to4(limbs), false);
  RecordProperty("ellipsoid_with_shortcuts", std::to_string(ellipsoid_with));
  RecordProperty("ellipsoid_without_shortcuts", std::to_string(ellipsoid_without));
  RecordProperty("limbs_with_shortcuts", std::to_string(limbs_with));
  RecordProperty("limbs_without_shortcuts", std::to_string(limbs_without));
  std::printf("max |mu_n difference|: ellipsoid %.4f (no short-cuts %.4f), limbs %.4f (no short-cuts %.4f)\n",
              ellipsoid_with, ellipsoid_without, limbs_with, limbs_without);
  EXPECT_LT(ellipsoid_with, 0.01);  // measured 0.0035 (0.0050 without short-cuts)
  EXPECT_LT(limbs_with, 0.005);     // measured 0.0017 (0.0001 without short-cuts)
}

TEST(Pipeline, RejectsMeshWithoutArea) {
  TriMesh flat;
  flat.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  flat.triangles = {{0, 1, 2}};
  EXPECT_THROW(build_mrg_from_mesh(flat), InputError);
}

TEST(Pipeline, OptionsAndParamsAreInverse) {
  PipelineOptions paper;
  EXPECT_EQ(mrg_params(paper).denoise, 0.0);
  PipelineOptions other;
  other.rnum = 5;
  other.denoise = 0.25;
  other.shortcut_edges = false;
  PipelineOptions no_resample;
  no_resample.resample = false;
  for (const PipelineOptions& o : {paper, other, no_resample}) {
    const PipelineOptions back = pipeline_options_for(mrg_params(o));
    EXPECT_EQ(mrg_params(back), mrg_params(o));
    EXPECT_EQ(back.denoise, o.denoise);
    EXPECT_FALSE(back.keep_parts);
  }
  MrgParams impossible = mrg_params(no_resample);
  impossible.resample_factor = 0.5;  // a factor without resampling
  EXPECT_THROW(pipeline_options_for(impossible), InputError);
}

TEST(Pipeline, DenoiseIsRecordedAndRejectsBadValues) {
  PipelineOptions o;
  o.denoise = 0.25;
  const PipelineResult r = build_mrg_from_mesh(make_icosphere(3), o);
  EXPECT_EQ(r.mrg.params.denoise, 0.25);
  EXPECT_EQ(r.mrg.node_count(), 7u);  // still a sphere
  for (double bad : {-0.1, std::nan("")}) {
    o.denoise = bad;
    EXPECT_THROW(build_mrg_from_mesh(make_icosphere(2), o), InputError);
  }
}

// Mean |mu_n difference| at common vertices between a clean mesh and its
// noisy copy, both built with `denoise` (no resampling, so vertices are shared).
double mean_mu_difference(const TriMesh& clean, const TriMesh& noisy, double denoise) {
  PipelineOptions options;
  options.resample = false;
  options.denoise = denoise;
  const Mrg a = build_mrg_from_mesh(clean, options).mrg, b = build_mrg_from_mesh(noisy, options).mrg;
  double sum = 0;
  for (std::size_t v = 0; v < clean.vertex_count(); ++v) sum += std::abs(a.vertex_mu_n[v] - b.vertex_mu_n[v]);
  return sum / static_cast<double>(clean.vertex_count());
}

TEST(Pipeline, DenoiseBringsNoisyMuBackTowardsTheClean) {
  const TriMesh limbs = make_limbs(4);
  const double r = std::sqrt(0.005 * surface_area(limbs));
  const TriMesh noisy = add_gaussian_noise(limbs, 0.1 * r, 11);  // like beast in Table 1 (docs/table1.md)
  const double off = mean_mu_difference(limbs, noisy, 0.0), on = mean_mu_difference(limbs, noisy, 0.25);
  std::printf("mean |mu_n difference| clean vs noisy: %.4f without denoising, %.4f with 0.25\n", off, on);
  EXPECT_LT(on, 0.6 * off);
}

// Mean |mu_n difference| over the vertices `holed` keeps, between `closed`
// and `holed` (the same vertices, some triangles removed) built with
// `fill_holes`.
double mean_mu_difference_with_holes(const TriMesh& closed, const TriMesh& holed, double fill_holes) {
  PipelineOptions options;
  options.resample = false;
  options.fill_holes = fill_holes;
  const PipelineResult a = build_mrg_from_mesh(closed, options), b = build_mrg_from_mesh(holed, options);
  double sum = 0;
  std::size_t count = 0;
  for (std::size_t v = 0; v < closed.vertex_count(); ++v) {
    const std::uint32_t va = a.input.vertices[v], vb = b.input.vertices[v];
    if (va == kDropped || vb == kDropped) continue;
    sum += std::abs(a.mrg.vertex_mu_n[va] - b.mrg.vertex_mu_n[vb]);
    ++count;
  }
  return sum / static_cast<double>(count);
}

TEST(Pipeline, ClosingHolesBringsMuBackTowardsTheClosedSurface) {
  const TriMesh limbs = make_limbs(4);
  // Three holes: the triangles within 0.08 of three vertices far apart.
  TriMesh holed = limbs;
  for (std::uint32_t centre : {0u, static_cast<std::uint32_t>(limbs.vertex_count() / 3),
                               static_cast<std::uint32_t>(2 * limbs.vertex_count() / 3)})
    std::erase_if(holed.triangles,
                  [&](const Triangle& t) { return distance(limbs.positions[t[0]], limbs.positions[centre]) < 0.08; });
  ASSERT_LT(holed.triangle_count(), limbs.triangle_count());
  const double off = mean_mu_difference_with_holes(limbs, holed, 0.0);
  const double on = mean_mu_difference_with_holes(limbs, holed, 0.05);
  std::printf("mean |mu_n difference| closed vs holed: %.4f open, %.4f closed again\n", off, on);
  EXPECT_LT(on, 0.5 * off);
  PipelineOptions options;
  options.fill_holes = 0.05;
  EXPECT_EQ(build_mrg_from_mesh(holed, options).mrg.params.fill_holes, 0.05);
  options.fill_holes = 1.5;
  EXPECT_THROW(build_mrg_from_mesh(holed, options), InputError);
}

}  // namespace
}  // namespace topomatch
