// Rules of eqs. (5)-(7), (9)-(10) and CellParams::validate, against closed forms and brute force.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "irbl/cell/beta_rule.hpp"
#include "irbl/cell/cell_params.hpp"
#include "irbl/cell/cell_samples.hpp"
#include "irbl/cell/cwvd.hpp"
#include "irbl/cell/heading_rule.hpp"
#include "irbl/cell/waypoint_rule.hpp"

namespace {

using irbl::Vec3;
using namespace irbl::cell;

// beta over a sequence of (decay?, steps) segments vs the closed form of the linear ODE
// beta' = -k (beta - target): beta(t) = target + (beta0 - target) e^{-k t}, piecewise.
TEST(BetaRule, MatchesClosedFormOverStepSequence) {
  const double k = 1.3;
  const double dt = 0.05;
  const double beta_d = 0.5;
  const struct {
    bool decay;
    int steps;
  } segments[] = {{true, 37}, {false, 11}, {true, 5}, {false, 80}};
  double beta = 2.0;
  double exact = 2.0;
  for (const auto& seg : segments) {
    const double target = seg.decay ? 0.0 : beta_d;
    for (int i = 0; i < seg.steps; ++i) beta = advance_beta(beta, seg.decay, beta_d, k, dt);
    exact = target + (exact - target) * std::exp(-k * dt * seg.steps);
    EXPECT_NEAR(beta, exact, 1e-12);
  }
}

TEST(BetaRule, DecayConditionIsEq5FirstCase) {
  const Vec3 p = Vec3::Zero();
  EXPECT_TRUE(beta_decay_active(p, Vec3(0.5, 0, 0), Vec3(2.0, 0, 0), 1.0, 1.0));
  EXPECT_FALSE(beta_decay_active(p, Vec3(1.5, 0, 0), Vec3(4.0, 0, 0), 1.0, 1.0));  // c_B far enough
  EXPECT_FALSE(beta_decay_active(p, Vec3(0.5, 0, 0), Vec3(1.2, 0, 0), 1.0, 1.0));  // c_S close to c_B
}

TEST(WaypointRule, RotationIsAboutZThroughTheRobot) {
  const Vec3 p(1, 1, 2);
  const Vec3 wp(4, 1, 3);                             // 3 m ahead in +x, 1 m up
  const Vec3 r = rotated_waypoint(p, wp, 0.0, true);  // +90 deg: to +y
  EXPECT_NEAR(r.x(), 1.0, 1e-12);
  EXPECT_NEAR(r.y(), 4.0, 1e-12);
  EXPECT_NEAR(r.z(), 3.0, 1e-12);
  const Vec3 rc = rotated_waypoint(p, wp, 0.1, false);  // clockwise by pi/2 - 0.1
  const double a = -(M_PI / 2 - 0.1);
  EXPECT_NEAR(rc.x(), 1.0 + 3.0 * std::cos(a), 1e-12);
  EXPECT_NEAR(rc.y(), 1.0 + 3.0 * std::sin(a), 1e-12);
}

// p_bar over rotated / direct segments with fixed p and wp vs the closed form.
TEST(WaypointRule, MatchesClosedFormOverStepSequence) {
  const Vec3 p(0, 0, 1);
  const Vec3 wp(5, 2, 1.5);
  const double k = 0.8;
  const double dt = 0.05;
  const Vec3 rot = rotated_waypoint(p, wp, 0.1, true);
  WaypointRuleState s{Vec3(-1, 3, 0), false};
  Vec3 exact = s.p_bar;
  const struct {
    bool rotate;
    int steps;
  } segments[] = {{false, 10}, {true, 40}, {false, 25}, {true, 3}};
  for (const auto& seg : segments) {
    for (int i = 0; i < seg.steps; ++i) advance_p_bar(s, p, wp, seg.rotate, 0.1, true, k, dt);
    const Vec3 target = seg.rotate ? rot : wp;
    exact = target + (exact - target) * std::exp(-k * dt * seg.steps);
    EXPECT_LT((s.p_bar - exact).norm(), 1e-12);
    EXPECT_EQ(s.rotated, seg.rotate);
  }
}

TEST(WaypointRule, ResetOnlyInRotatedModeWhenDirectCentroidIsFarther) {
  const Vec3 p = Vec3::Zero();
  const Vec3 rotated(0, 3, 0);  // R(pi/2 - eps) wp, |rotated - p| = 3
  WaypointRuleState s{rotated, true};
  EXPECT_TRUE(p_bar_reset_due(s, p, Vec3(0.5, 0, 0), Vec3(1.5, 0, 0), rotated, 0.1));
  EXPECT_FALSE(p_bar_reset_due(s, p, Vec3(1.5, 0, 0), Vec3(0.5, 0, 0), rotated, 0.1));
  // Eq. (7) also needs p_bar = R wp: 0.29 m off (within 10 % of 3 m) counts, 0.31 m does not.
  s.p_bar = rotated + Vec3(0.29, 0, 0);
  EXPECT_TRUE(p_bar_reset_due(s, p, Vec3(0.5, 0, 0), Vec3(1.5, 0, 0), rotated, 0.1));
  s.p_bar = rotated + Vec3(0.0, -0.31, 0);
  EXPECT_FALSE(p_bar_reset_due(s, p, Vec3(0.5, 0, 0), Vec3(1.5, 0, 0), rotated, 0.1));
  EXPECT_TRUE(p_bar_reset_due(s, p, Vec3(0.5, 0, 0), Vec3(1.5, 0, 0), rotated, 1.0));
  s.p_bar = rotated;
  s.rotated = false;
  EXPECT_FALSE(p_bar_reset_due(s, p, Vec3(0.5, 0, 0), Vec3(1.5, 0, 0), rotated, 0.1));
  EXPECT_TRUE(rotation_active(p, Vec3(0.5, 0, 0), Vec3(2, 0, 0), 1.0, 1.0));
  EXPECT_FALSE(rotation_active(p, Vec3(0.5, 0, 0), Vec3(1, 0, 0), 1.0, 1.0));
}

TEST(HeadingRule, Eqs9And10) {
  const Vec3 p(1, 0, 0);
  const Vec3 proj(2, 0.5, 0);
  // Centroid ahead: advance to proj_W.
  HeadingDecision d = heading_rule(p, Vec3::UnitX(), Vec3(3, 0, 0), proj, 0.0);
  EXPECT_TRUE(d.advance);
  EXPECT_LT((d.desired_position - proj).norm(), 1e-15);
  EXPECT_LT((d.desired_heading - Vec3::UnitX()).norm(), 1e-15);
  // Centroid behind with f_x = 180 (cos = 0): hold and turn.
  d = heading_rule(p, Vec3::UnitX(), Vec3(-1, 0.1, 0), proj, 0.0);
  EXPECT_FALSE(d.advance);
  EXPECT_LT((d.desired_position - p).norm(), 1e-15);
  EXPECT_LT((d.desired_heading - Vec3(-2, 0.1, 0).normalized()).norm(), 1e-12);
  // f_x = 360: always advance.
  d = heading_rule(p, Vec3::UnitX(), Vec3(-1, 0, 0), proj, -1.0);
  EXPECT_TRUE(d.advance);
  // Tiny ||c_B - p||: keep the current heading.
  d = heading_rule(p, Vec3::UnitY(), p + Vec3(1e-9, 0, 0), proj, 0.0);
  EXPECT_LT((d.desired_heading - Vec3::UnitY()).norm(), 1e-15);
}

// beta_min (eq. 6): the golden-section search against a brute-force scan of the same objective.
TEST(BetaMin, SearchMatchesBruteForceScan) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto samples = std::make_unique<CellSamples>();
  auto dist = std::make_unique<SampleDistances>();
  int compared = 0;
  for (int trial = 0; trial < 6; ++trial) {
    CellRegion region;
    region.center = Vec3::Zero();
    region.radius = 1.5;
    for (int f = 0; f < 3; ++f) {
      irbl::geom::HalfSpace h;
      const Vec3 nb = Vec3(u(rng), u(rng), u(rng)).normalized() * (1.0 + 0.5 * u(rng));
      ASSERT_EQ(cwvd_halfspace(Vec3::Zero(), 0.2, nb, 0.2, 0.5, &h), CwvdStatus::kOk);
      ASSERT_EQ(region.faces.push_back(h), irbl::ContainerStatus::kOk);
    }
    ASSERT_EQ(samples->build(region, 0.15, 0), SampleStatus::kOk);
    const Vec3 p_bar = Vec3(u(rng), u(rng), u(rng)).normalized() * 5.0;  // outside B: c_B hugs the boundary
    dist->compute(samples->points(), p_bar);
    const double d_u = 0.3;
    const double lo = 0.02;
    const double hi = 25.0;
    const BetaMinResult r = search_beta_min(samples->points(), *dist, region, d_u, lo, hi, 30);
    auto cost = [&](double beta) {
      const double bd = region.boundary_distance(density_centroid(samples->points(), *dist, beta));
      return (bd - d_u) * (bd - d_u);
    };
    double best_beta = lo;
    double best_cost = cost(lo);
    for (int k = 1; k <= 250; ++k) {
      const double beta = lo * std::pow(hi / lo, k / 250.0);
      const double c = cost(beta);
      if (c < best_cost) {
        best_cost = c;
        best_beta = beta;
      }
    }
    // Same optimum value (the objective can be flat near its zero, so compare costs) and, where the
    // optimum is a crossing, the same beta within the scan resolution.
    EXPECT_LE(cost(r.beta_min), best_cost + 1e-4) << "trial " << trial;
    if (best_cost < 1e-4) {  // a crossing: dist = d_u within 1 cm
      EXPECT_NEAR(std::log(r.beta_min), std::log(best_beta), 0.1) << "trial " << trial;
      ++compared;
    }
  }
  EXPECT_GE(compared, 3);
}

TEST(CellParams, DefaultsArePaperValuesAndValid) {
  const CellParams p;
  EXPECT_TRUE(p.validate().ok());
  EXPECT_DOUBLE_EQ(p.d_u, 0.3);
  EXPECT_DOUBLE_EQ(p.beta_d, 0.5);
  EXPECT_DOUBLE_EQ(p.cwvd_epsilon, 0.5);
  EXPECT_DOUBLE_EQ(p.r_s, 5.0);
  EXPECT_DOUBLE_EQ(p.delta, 0.2);
  EXPECT_DOUBLE_EQ(p.dt(), 0.05);
}

TEST(CellParams, ValidateNamesTheBadField) {
  CellParams p;
  p.d_u = NAN;
  EXPECT_EQ(p.validate().field, ParamField::kDu);
  EXPECT_EQ(p.validate().error, ParamError::kNotFinite);
  p = CellParams{};
  p.d3 = -1.0;
  EXPECT_EQ(p.validate().field, ParamField::kD3);
  EXPECT_EQ(p.validate().error, ParamError::kNotPositive);
  p = CellParams{};
  p.cwvd_epsilon = 0.7;
  EXPECT_EQ(p.validate().field, ParamField::kCwvdEpsilon);
  EXPECT_EQ(p.validate().error, ParamError::kOutOfRange);
  p = CellParams{};
  p.d_u = -0.1;
  EXPECT_EQ(p.validate().error, ParamError::kNegative);
  p = CellParams{};
  p.sample_spacing = 0.0;
  EXPECT_EQ(p.validate().field, ParamField::kSampleSpacing);
  p = CellParams{};
  p.fov.fx_deg = 400;
  EXPECT_EQ(p.validate().field, ParamField::kFovFx);
  p = CellParams{};
  p.beta_search_max = 0.01;
  EXPECT_EQ(p.validate().field, ParamField::kBetaSearchMax);
  p = CellParams{};
  p.cell_rate_hz = INFINITY;
  EXPECT_EQ(p.validate().field, ParamField::kCellRateHz);
  EXPECT_STREQ(to_string(ParamField::kCellRateHz), "cell_rate_hz");
  p = CellParams{};
  p.ciri_back_extent = -0.5;
  EXPECT_EQ(p.validate().field, ParamField::kCiriBackExtent);
  EXPECT_EQ(p.validate().error, ParamError::kNegative);
  p = CellParams{};
  p.p_bar_reset_tolerance = 1.5;
  EXPECT_EQ(p.validate().field, ParamField::kPBarResetTolerance);
  EXPECT_EQ(p.validate().error, ParamError::kOutOfRange);
  EXPECT_STREQ(to_string(ParamField::kPBarResetTolerance), "p_bar_reset_tolerance");
  p = CellParams{};
  p.escape_clearance = NAN;
  EXPECT_EQ(p.validate().field, ParamField::kEscapeClearance);
  EXPECT_STREQ(to_string(ParamField::kEscapeClearance), "escape_clearance");
  p = CellParams{};
  p.escape_max_step = p.r_s + 1.0;
  EXPECT_EQ(p.validate().field, ParamField::kEscapeMaxStep);
  EXPECT_EQ(p.validate().error, ParamError::kOutOfRange);
  p.escape_max_step = -0.1;
  EXPECT_EQ(p.validate().error, ParamError::kNegative);
  EXPECT_STREQ(to_string(ParamField::kEscapeMaxStep), "escape_max_step");
  p = CellParams{};
  p.hold_brake_lead = 2.5;
  EXPECT_EQ(p.validate().field, ParamField::kHoldBrakeLead);
  EXPECT_EQ(p.validate().error, ParamError::kOutOfRange);
  EXPECT_STREQ(to_string(ParamField::kHoldBrakeLead), "hold_brake_lead");
}

}  // namespace
