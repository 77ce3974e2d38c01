// FoV presets (issue 3, item 4): hand-computed visible / invisible directions.
#include <gtest/gtest.h>

#include <cmath>

#include "irbl/cell/field_of_view.hpp"

namespace {

using irbl::Vec3;
using irbl::cell::FieldOfView;
using irbl::cell::FovFrame;

Vec3 dir(double az_deg, double el_deg) {
  const double a = az_deg * M_PI / 180.0;
  const double e = el_deg * M_PI / 180.0;
  return {std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e)};
}

TEST(FieldOfView, LimPreset) {  // {180, 59, -20}: |az| <= 90, el in [-49.5, 9.5]
  const FovFrame f(Vec3::Zero(), Vec3::UnitX(), FieldOfView::lim());
  EXPECT_TRUE(f.contains(dir(0, 0)));
  EXPECT_TRUE(f.contains(dir(89, 9)));
  EXPECT_TRUE(f.contains(dir(-89, -49)));
  EXPECT_FALSE(f.contains(dir(0, 10)));
  EXPECT_FALSE(f.contains(dir(0, -50)));
  EXPECT_FALSE(f.contains(dir(91, 0)));
  EXPECT_FALSE(f.contains(dir(180, 0)));
  EXPECT_FALSE(f.contains(dir(0, -90)));  // straight down is outside the 59 deg window
}

TEST(FieldOfView, HalfPreset) {  // {180, 180, -90}: |az| <= 90, el in [-90, 0]
  const FovFrame f(Vec3::Zero(), Vec3::UnitX(), FieldOfView::half());
  EXPECT_TRUE(f.contains(dir(0, -1)));
  EXPECT_TRUE(f.contains(dir(60, -45)));
  EXPECT_TRUE(f.contains(Vec3(0, 0, -1)));  // straight down
  EXPECT_FALSE(f.contains(dir(0, 5)));
  EXPECT_FALSE(f.contains(dir(100, -30)));
  EXPECT_FALSE(f.contains(Vec3(0, 0, 1)));
}

TEST(FieldOfView, FullPreset) {  // {180, 360, 0}: front half-space
  const FovFrame f(Vec3::Zero(), Vec3::UnitX(), FieldOfView::full());
  EXPECT_TRUE(f.contains(dir(0, 85)));
  EXPECT_TRUE(f.contains(dir(-80, -85)));
  EXPECT_TRUE(f.contains(Vec3(0, 0, 1)));
  EXPECT_FALSE(f.contains(dir(95, 0)));
  EXPECT_FALSE(f.contains(dir(179, 30)));
}

TEST(FieldOfView, Planar2dPresetSeesEverything) {
  const FovFrame f(Vec3::Zero(), Vec3::UnitX(), FieldOfView::planar_2d());
  for (double az = -180; az <= 180; az += 15) EXPECT_TRUE(f.contains(dir(az, 0)));
  EXPECT_TRUE(FieldOfView::planar_2d().planar());
  EXPECT_DOUBLE_EQ(FieldOfView::planar_2d().cos_half_horizontal(), -1.0);
}

TEST(FieldOfView, FrameFollowsHeadingYawAndOrigin) {
  const Vec3 o(1, 2, 3);
  // Heading toward +y, tilted up: the frame uses its horizontal part only.
  const FovFrame f(o, Vec3(0, 1, 1), FieldOfView::full());
  EXPECT_TRUE(f.contains(o + Vec3(0, 1, 0)));
  EXPECT_TRUE(f.contains(o + Vec3(0.9, 0.1, 0)));
  EXPECT_FALSE(f.contains(o + Vec3(0, -1, 0)));
  EXPECT_FALSE(f.contains(o + Vec3(1, -0.1, 0)));
  EXPECT_TRUE(f.contains(o));  // the robot's own position is in W
  // Narrow horizontal FoV of 60 deg: 29 deg in, 31 deg out.
  const FovFrame g(Vec3::Zero(), Vec3::UnitX(), FieldOfView{60, 360, 0});
  EXPECT_TRUE(g.contains(dir(29, 0)));
  EXPECT_FALSE(g.contains(dir(31, 0)));
  EXPECT_NEAR(FieldOfView::lim().cos_half_horizontal(), 0.0, 1e-15);
}

}  // namespace
