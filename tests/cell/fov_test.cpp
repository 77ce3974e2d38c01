// FoV presets: hand-computed visible / invisible directions.
#include <gtest/gtest.h>

#include <cmath>

#include "irbl/cell/field_of_view.hpp"
#include "irbl/cell/sensor_band.hpp"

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

// ---- sensor band (sensor_band.hpp) --------------------------------------------------------

using irbl::cell::SensorBand;

Eigen::Quaterniond roll(double deg) { return Eigen::Quaterniond(Eigen::AngleAxisd(deg * M_PI / 180.0, Vec3::UnitX())); }
Eigen::Quaterniond pitch(double deg) { return Eigen::Quaterniond(Eigen::AngleAxisd(deg * M_PI / 180.0, Vec3::UnitY())); }

TEST(SensorBand, FromMountMatchesTheAnalyticBands) {
  // 0.25 deg elevation grid, rounded inward: each band within one step inside the analytic one.
  auto expect_band = [](const SensorBand& c, double lo, double hi) {
    EXPECT_GE(c.elevation_min_deg, lo - 1e-9);
    EXPECT_LE(c.elevation_min_deg, lo + 0.25 + 1e-9);
    EXPECT_LE(c.elevation_max_deg, hi + 1e-9);
    EXPECT_GE(c.elevation_max_deg, hi - 0.25 - 1e-9);
    EXPECT_TRUE(c.valid());
  };
  // MID-360 window -7..52 deg. Upright: the window itself; the yaw of the mount does not matter.
  expect_band(SensorBand::from_mount(Eigen::Quaterniond::Identity(), -7.0, 52.0), -7.0, 52.0);
  expect_band(SensorBand::from_mount(Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Vec3::UnitZ())), -7.0, 52.0), -7.0,
              52.0);
  // Inverted (roll 180 deg): elevation e maps to -e.
  expect_band(SensorBand::from_mount(roll(180.0), -7.0, 52.0), -52.0, 7.0);
  // Pitched by t: at the azimuths along the pitch axis' normal the window is shifted by +-t, so only
  // [-7 + t, 52 - t] is seen all round (sin e' = sin e cos t +- cos e sin t at azimuth 0 / 180).
  expect_band(SensorBand::from_mount(pitch(10.0), -7.0, 52.0), -7.0 + 10.0, 52.0 - 10.0);
  expect_band(SensorBand::from_mount(pitch(-20.0), -7.0, 52.0), -7.0 + 20.0, 52.0 - 20.0);
}

// Which neighbours see us (the pipeline's blind-neighbour lead): elevation of `to` from `from`
// against the band, on the analytic tan(e) = dz / horizontal distance.
TEST(SensorBand, SeesExactlyTheElevationsInsideTheBand) {
  const SensorBand upright{-7.0, 52.0};
  const Vec3 from(1, 2, 3);
  auto at = [&](double elevation_deg, double range) {
    const double e = elevation_deg * M_PI / 180.0;
    return Vec3(from + range * Vec3(std::cos(e) * std::cos(0.4), std::cos(e) * std::sin(0.4), std::sin(e)));
  };
  EXPECT_TRUE(upright.sees(from, at(0.0, 5.0)));
  EXPECT_TRUE(upright.sees(from, at(-6.9, 5.0)));
  EXPECT_FALSE(upright.sees(from, at(-7.1, 5.0)));
  EXPECT_TRUE(upright.sees(from, at(51.9, 2.0)));
  EXPECT_FALSE(upright.sees(from, at(52.1, 2.0)));
  // A robot 1.5 m below and 3 m away (elevation -26.6 deg) is unseen; 15 m away (-5.7 deg) is seen.
  EXPECT_FALSE(upright.sees(from, from + Vec3(3.0, 0.0, -1.5)));
  EXPECT_TRUE(upright.sees(from, from + Vec3(15.0, 0.0, -1.5)));
  // Straight above or below: outside; the same point: seen (no direction).
  EXPECT_FALSE(upright.sees(from, from + Vec3(0, 0, 1)));
  EXPECT_FALSE(upright.sees(from, from - Vec3(0, 0, 1)));
  EXPECT_TRUE(upright.sees(from, from));
  // No band: everything.
  EXPECT_TRUE(SensorBand{}.sees(from, from - Vec3(0, 0, 1)));
}

TEST(SensorBand, EmptyOrBadWindowsAreInvalid) {
  // A -7..10 deg window pitched 20 deg would need [13, -10]: nothing is seen at every azimuth (the
  // zenith and the nadir are at +-70 deg in the sensor frame, outside the window too).
  EXPECT_FALSE(SensorBand::from_mount(pitch(20.0), -7.0, 10.0).valid());
  // Pitched 40 deg, the MID-360 window misses the horizon band ([33, 12] is empty) but the zenith is
  // at 50 deg in the sensor frame: the cap above 180 - 40 - 52 = 88 deg is seen all round.
  const SensorBand cap = SensorBand::from_mount(pitch(40.0), -7.0, 52.0);
  EXPECT_TRUE(cap.valid());
  EXPECT_NEAR(cap.elevation_min_deg, 88.0, 0.25 + 1e-9);
  EXPECT_DOUBLE_EQ(cap.elevation_max_deg, 90.0);
  EXPECT_FALSE(SensorBand::from_mount(Eigen::Quaterniond::Identity(), 10.0, 5.0).valid());
  EXPECT_FALSE(SensorBand::from_mount(Eigen::Quaterniond::Identity(), std::nan(""), 5.0).valid());
  EXPECT_TRUE(SensorBand{}.unlimited());
  EXPECT_FALSE((SensorBand{-7.0, 52.0}.unlimited()));
  EXPECT_FALSE((SensorBand{-7.0, 91.0}.valid()));
}

TEST(FieldOfView, SensorBandNarrowsTheElevationOfEveryPreset) {
  const SensorBand upright{-7.0, 52.0};
  // full {180, 360, 0} within -7..52: the front half-space above -7 deg.
  const FovFrame full(Vec3::Zero(), Vec3::UnitX(), FieldOfView::full(), upright);
  EXPECT_TRUE(full.contains(dir(0, -6)));
  EXPECT_TRUE(full.contains(dir(80, 51)));
  EXPECT_FALSE(full.contains(dir(0, -8)));
  EXPECT_FALSE(full.contains(dir(-60, -45)));  // where the Table 2 neighbour was hidden
  EXPECT_FALSE(full.contains(dir(0, 53)));
  EXPECT_FALSE(full.contains(dir(120, 0)));  // the preset's azimuth limit still holds
  // lim {180, 59, -20} = -49.5..9.5 within the inverted window -52..7: -49.5..7.
  const FovFrame lim(Vec3::Zero(), Vec3::UnitX(), FieldOfView::lim(), SensorBand{-52.0, 7.0});
  EXPECT_TRUE(lim.contains(dir(0, -49)));
  EXPECT_TRUE(lim.contains(dir(0, 6.9)));
  EXPECT_FALSE(lim.contains(dir(0, 8)));
  EXPECT_FALSE(lim.contains(dir(0, -50)));
  // half {180, 180, -90} = -90..0 within the upright window: -7..0.
  const FovFrame half(Vec3::Zero(), Vec3::UnitX(), FieldOfView::half(), upright);
  EXPECT_TRUE(half.contains(dir(30, -3)));
  EXPECT_FALSE(half.contains(dir(30, -10)));
  EXPECT_FALSE(half.contains(dir(30, 1)));
  // Disjoint bands leave the robot's own position only.
  const FovFrame none(Vec3(1, 2, 3), Vec3::UnitX(), FieldOfView::lim(), SensorBand{20.0, 52.0});
  EXPECT_TRUE(none.contains(Vec3(1, 2, 3)));
  for (double el = -90; el <= 90; el += 5) EXPECT_FALSE(none.contains(Vec3(1, 2, 3) + dir(0, el)));
  // A planar FoV (the 2D cell) has no elevation, so the band does not apply.
  const FovFrame planar(Vec3::Zero(), Vec3::UnitX(), FieldOfView::planar_2d(), upright);
  EXPECT_TRUE(planar.contains(dir(0, -30)));
}

TEST(FieldOfView, ElevationWindowIsThePresetCutToTheBand) {
  using irbl::cell::elevation_window;
  using irbl::cell::SensorBand;
  const SensorBand upright{-7.0, 52.0};
  const auto expect_window = [](const SensorBand& w, double lo, double hi) {
    EXPECT_DOUBLE_EQ(w.elevation_min_deg, lo);
    EXPECT_DOUBLE_EQ(w.elevation_max_deg, hi);
  };
  expect_window(elevation_window(FieldOfView::lim()), -49.5, 9.5);
  expect_window(elevation_window(FieldOfView::half()), -90.0, 0.0);
  EXPECT_TRUE(elevation_window(FieldOfView::full()).unlimited());
  expect_window(elevation_window(FieldOfView::full(), upright), -7.0, 52.0);
  expect_window(elevation_window(FieldOfView::lim(), upright), -7.0, 9.5);
  expect_window(elevation_window(FieldOfView::half(), upright), -7.0, 0.0);
  expect_window(elevation_window(FieldOfView::lim(), SensorBand{-52.0, 7.0}), -49.5, 7.0);
  const SensorBand none = elevation_window(FieldOfView::lim(), SensorBand{20.0, 52.0});
  EXPECT_GT(none.elevation_min_deg, none.elevation_max_deg);  // disjoint: empty
  EXPECT_TRUE(elevation_window(FieldOfView::planar_2d(), upright).unlimited());
}

}  // namespace
