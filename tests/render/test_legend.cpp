#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/error.h"
#include "mesh/generate.h"
#include "pixels.h"
#include "render/render.h"

namespace topomatch {
namespace {

using testing::near_color;

// An elongated ellipsoid with |x| / 3 * top as its values: red in the middle,
// reaching `top` at the tips.
struct Field {
  TriMesh mesh = make_ellipsoid(3.0, 0.8, 0.8, 4);
  std::vector<double> values;
  explicit Field(double top) {
    for (const Vec3& p : mesh.positions) values.push_back(std::abs(p[0]) / 3.0 * top);
  }
};

RenderOptions flat_view() {
  RenderOptions o;
  o.width = 400;
  o.height = 240;
  o.yaw_degrees = 0;
  o.pitch_degrees = 0;
  o.lighting = false;  // colours exactly as the map gives them (up to anti-aliasing)
  return o;
}

// How many pixels in columns [x0, x1) are within `tolerance` of colour c.
int count_near(const Image& image, int x0, int x1, Color c, int tolerance = 10) {
  int n = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = x0; x < x1; ++x) n += near_color(image.at(x, y), c, tolerance);
  }
  return n;
}

TEST(ScalarLegend, UnitScaleSaysWhichEndIsNotReached) {
  const ScalarLegend paper = scalar_legend({0.0, 0.3, 0.7}, ColorScale::unit);
  EXPECT_EQ(paper.bar_low, 0.0);
  EXPECT_EQ(paper.bar_high, 1.0);
  EXPECT_EQ(paper.present_low, 0.0);
  EXPECT_EQ(paper.present_high, 0.7);
  EXPECT_NE(paper.note.find("0.70"), std::string::npos) << paper.note;
  EXPECT_NE(paper.note.find("blue end"), std::string::npos) << paper.note;
  ASSERT_EQ(paper.ticks.size(), 5u);
  EXPECT_EQ(paper.ticks.front().second, "0.00");
  EXPECT_EQ(paper.ticks.back().second, "1.00");

  EXPECT_TRUE(scalar_legend({0.0, 0.5, 1.0}, ColorScale::unit).note.empty());
  EXPECT_NE(scalar_legend({0.2, 1.0}, ColorScale::unit).note.find("red end"), std::string::npos);
  // Colours clamp to [0, 1], so the legend does too.
  EXPECT_EQ(scalar_legend({-0.5, 1.5}, ColorScale::unit).present_high, 1.0);
}

TEST(ScalarLegend, ValuesScaleSpansTheValuesPresent) {
  const ScalarLegend s = scalar_legend({0.1, 0.4, 0.6}, ColorScale::values);
  EXPECT_EQ(s.bar_low, 0.1);
  EXPECT_EQ(s.bar_high, 0.6);
  EXPECT_EQ(s.ticks.front().second, "0.10");
  EXPECT_EQ(s.ticks.back().second, "0.60");
  const ScalarLegend flat = scalar_legend({0.3, 0.3}, ColorScale::values);
  EXPECT_LT(flat.bar_low, 0.3);
  EXPECT_GT(flat.bar_high, 0.3);
}

TEST(ScalarLegend, RefusesEmptyAndNonFiniteValues) {
  EXPECT_THROW(scalar_legend({}, ColorScale::unit), InputError);
  EXPECT_THROW(scalar_legend({0.1, std::numeric_limits<double>::quiet_NaN()}, ColorScale::values), InputError);
}

TEST(ScalarPicture, WithoutLegendOnTheUnitScaleItIsThePlainPicture) {
  const Field f(0.7);
  const RenderOptions o = flat_view();
  ScalarPictureOptions picture;
  picture.legend = false;
  EXPECT_EQ(render_scalar_picture(f.mesh, f.values, 8, o, picture).pixels,
            render_scalar(f.mesh, f.values, 8, o).pixels);
}

TEST(ScalarPicture, ColourBarShowsBothEndsOfTheMap) {
  const Field f(0.7);
  const RenderOptions o = flat_view();
  const Image image = render_scalar_picture(f.mesh, f.values, 8, o);
  ASSERT_EQ(image.width, o.width);
  ASSERT_EQ(image.height, o.height);
  const int column = 320;  // the bar column is at most 120 pixels wide at this width
  EXPECT_GT(count_near(image, column, o.width, scalar_color(0.99)), 20);
  EXPECT_GT(count_near(image, column, o.width, scalar_color(0.01)), 20);
  // On the unit scale the mesh (values up to 0.7) shows no colour from the blue end.
  EXPECT_EQ(count_near(image, 0, 300, scalar_color(0.97), 6), 0);
}

TEST(ScalarPicture, ValuesScaleReachesTheBlueEndOnTheMesh) {
  const Field f(0.7);
  const RenderOptions o = flat_view();
  ScalarPictureOptions picture;
  picture.legend = false;
  picture.scale = ColorScale::values;
  const Image image = render_scalar_picture(f.mesh, f.values, 8, o, picture);
  EXPECT_GT(count_near(image, 0, o.width, scalar_color(0.97), 10), 10);
  EXPECT_GT(count_near(image, 0, o.width, scalar_color(0.02), 10), 10);
}

TEST(ScalarPicture, RefusesALegendOnATinyPicture) {
  const Field f(1.0);
  RenderOptions o = flat_view();
  o.width = 120;
  o.height = 90;
  EXPECT_THROW(render_scalar_picture(f.mesh, f.values, 8, o), InputError);
  ScalarPictureOptions picture;
  picture.legend = false;
  EXPECT_NO_THROW(render_scalar_picture(f.mesh, f.values, 8, o, picture));
}

}  // namespace
}  // namespace topomatch
