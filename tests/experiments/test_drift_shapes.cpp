// The drift credit (docs/matching.md section 14) on generated shapes of
// different classes: it absorbs only attribute near a range boundary, so
// clearly different shapes stay apart. Without the reach, at a level with two
// adjacent matched elements any difference of area is "explained" by a move
// across their boundary (the level's total is the same on both sides), and an
// ellipsoid and a torus were equal at rnum 4.

#include <gtest/gtest.h>

#include "db/preset.h"
#include "match/match.h"
#include "mesh/synth.h"
#include "reeb/pipeline.h"

namespace topomatch {
namespace {

struct Pair {
  Mrg ellipsoid, torus;
};

Pair ellipsoid_and_torus(const PipelineOptions& p) {
  SynthOptions so;
  so.instances_per_class = 1;
  const SynthCollection c = make_synth_collection(so);
  EXPECT_EQ(c.shapes[0].class_name, "ellipsoid");
  EXPECT_EQ(c.shapes[2].class_name, "torus");
  return {build_mrg_from_mesh(c.shapes[0].mesh, p).mrg, build_mrg_from_mesh(c.shapes[2].mesh, p).mrg};
}

// Measured: 0.777 without the credit, 0.828 with it uncapped, 0.805 with the
// default preset's reach, 0.811 with the wide credit at the finest level too
// (the default preset).
TEST(DriftShapes, EllipsoidAndTorusStayApartUnderTheDefaultPreset) {
  Configuration c = preset_configuration(default_preset);
  c.pipeline.keep_parts = false;
  const Pair p = ellipsoid_and_torus(c.pipeline);
  MatchOptions plain = c.match;
  plain.drift_credit = false;
  const double without = match(p.ellipsoid, p.torus, plain).similarity;
  const double with = match(p.ellipsoid, p.torus, c.match).similarity;
  EXPECT_LT(with, 0.82);
  EXPECT_LT(with - without, 0.04);
}

// rnum 4, no area bins: 0.954 without the credit, 1.000 uncapped, 0.966 with
// the default reach.
TEST(DriftShapes, AtACoarseResolutionTheCreditDoesNotMakeThemEqual) {
  Configuration c = preset_configuration(default_preset);
  c.pipeline.keep_parts = false;
  c.pipeline.rnum = 4;
  c.pipeline.area_bins = 0;
  const Pair p = ellipsoid_and_torus(c.pipeline);
  EXPECT_LT(match(p.ellipsoid, p.torus, c.match).similarity, 0.98);
}

}  // namespace
}  // namespace topomatch
