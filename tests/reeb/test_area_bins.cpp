// The area-bin attribute (reeb/area_bins.h): shares of a(m) by curvature,
// consistent with equation (2), recorded in the parameters.

#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "mesh/generate.h"
#include "reeb/area_bins.h"
#include "reeb/pipeline.h"

namespace topomatch {
namespace {

TEST(AreaBins, ShareMovesLinearlyBetweenCentres) {
  EXPECT_EQ(curvature_share(0.0, 7).bin, 0u);
  EXPECT_EQ(curvature_share(std::nan(""), 7).bin, 0u);
  const CurvatureShare sphere = curvature_share(1.0, 7);
  EXPECT_EQ(sphere.bin, 1u);
  EXPECT_NEAR(sphere.upper, 0.5, 1e-12);
  EXPECT_EQ(curvature_share(1e9, 7).bin, 6u);
  EXPECT_EQ(curvature_share(1e9, 7).upper, 0.0);
  // Continuity: just below and above a centre.
  const double centre = std::exp2(2 - 1.5);
  EXPECT_NEAR(curvature_share(centre * (1 - 1e-9), 7).upper, 1.0, 1e-6);
  EXPECT_EQ(curvature_share(centre, 7).bin, 2u);
  EXPECT_NEAR(curvature_share(centre, 7).upper, 0.0, 1e-12);
}

TEST(AreaBins, PipelineRecordsThemAndTheySumToTheArea) {
  PipelineOptions o;
  o.area_bins = 7;
  o.keep_parts = false;
  const Mrg mrg = build_mrg_from_mesh(make_limbs(4), o).mrg;
  EXPECT_EQ(mrg.params.area_bins, 7u);
  EXPECT_FALSE(mrg.has_parts());
  ASSERT_EQ(mrg.area_bins.size(), mrg.node_count() * 7);
  validate_mrg(mrg);  // every node's bins sum to its a(m), non-negative
  // Limbs are more curved than the sphere of the figure's area: most of the
  // area lies above bin 1.
  double high = 0;
  for (std::uint32_t b = 2; b < 7; ++b) high += mrg.area_bins[b];
  EXPECT_GT(high, 0.5 * mrg.nodes[0].attr.a);
  // Without bins the MRG is the same otherwise.
  o.area_bins = 0;
  const Mrg plain = build_mrg_from_mesh(make_limbs(4), o).mrg;
  ASSERT_EQ(plain.node_count(), mrg.node_count());
  for (std::size_t i = 0; i < plain.node_count(); ++i) EXPECT_EQ(plain.nodes[i].attr, mrg.nodes[i].attr);
}

TEST(AreaBins, RefusesBadCounts) {
  PipelineOptions o;
  o.area_bins = max_area_bins + 1;
  EXPECT_THROW(build_mrg_from_mesh(make_icosphere(2), o), InputError);
  Mrg no_parts = build_mrg_from_mesh(make_icosphere(2), PipelineOptions{}).mrg;
  no_parts.part_offsets.clear();
  no_parts.part_triangles.clear();
  no_parts.vertex_mu_n.clear();
  EXPECT_THROW(add_curvature_area_bins(no_parts, make_icosphere(2), 4), InputError);
}

}  // namespace
}  // namespace topomatch
