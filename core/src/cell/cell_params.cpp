#include "irbl/cell/cell_params.hpp"

#include <cmath>

#include "irbl/config/capacities.hpp"

namespace irbl::cell {

namespace {

bool positive(double v, ParamField f, ParamCheck& out) {
  if (!std::isfinite(v)) {
    out = {f, ParamError::kNotFinite};
    return false;
  }
  if (!(v > 0.0)) {
    out = {f, ParamError::kNotPositive};
    return false;
  }
  return true;
}

bool non_negative(double v, ParamField f, ParamCheck& out) {
  if (!std::isfinite(v)) {
    out = {f, ParamError::kNotFinite};
    return false;
  }
  if (v < 0.0) {
    out = {f, ParamError::kNegative};
    return false;
  }
  return true;
}

bool in_range(bool ok, ParamField f, ParamCheck& out) {
  if (!ok) out = {f, ParamError::kOutOfRange};
  return ok;
}

}  // namespace

ParamCheck CellParams::validate() const {
  ParamCheck c;
  // The conjunction stops at the first failure, which is the one reported.
  const bool ok =
      non_negative(d_u, ParamField::kDu, c) && positive(beta_d, ParamField::kBetaD, c) &&
      non_negative(cwvd_epsilon, ParamField::kCwvdEpsilon, c) &&
      // epsilon > 0.5 makes the two robots' half-spaces overlap (cwvd.hpp), so it is refused although
      // the paper allows [0, 1].
      in_range(cwvd_epsilon <= 0.5, ParamField::kCwvdEpsilon, c) &&
      non_negative(rotation_offset, ParamField::kRotationOffset, c) &&
      in_range(rotation_offset < 1.5707963267948966, ParamField::kRotationOffset, c) &&
      positive(d1, ParamField::kD1, c) && positive(d2, ParamField::kD2, c) && positive(d3, ParamField::kD3, c) &&
      positive(d4, ParamField::kD4, c) && positive(r_s, ParamField::kRs, c) &&
      positive(k_beta, ParamField::kKBeta, c) && positive(k_wp, ParamField::kKWp, c) &&
      positive(delta, ParamField::kDelta, c) && in_range(delta < r_s, ParamField::kDelta, c) &&
      non_negative(obstacle_margin, ParamField::kObstacleMargin, c) &&
      positive(sample_spacing, ParamField::kSampleSpacing, c) &&
      in_range(sample_spacing < r_s, ParamField::kSampleSpacing, c) &&
      in_range(min_samples <= cap::kMaxCellSamples, ParamField::kMinSamples, c) &&
      positive(cell_rate_hz, ParamField::kCellRateHz, c) && positive(beta_search_min, ParamField::kBetaSearchMin, c) &&
      positive(beta_search_max, ParamField::kBetaSearchMax, c) &&
      in_range(beta_search_max > beta_search_min, ParamField::kBetaSearchMax, c) &&
      in_range(beta_search_iterations >= 1 && beta_search_iterations <= 64, ParamField::kBetaSearchIterations, c) &&
      non_negative(fov.fx_deg, ParamField::kFovFx, c) && in_range(fov.fx_deg <= 360.0, ParamField::kFovFx, c) &&
      non_negative(fov.fz_deg, ParamField::kFovFz, c) && in_range(fov.fz_deg <= 360.0, ParamField::kFovFz, c) &&
      in_range(std::isfinite(fov.fa_deg) && std::fabs(fov.fa_deg) <= 180.0, ParamField::kFovFa, c) &&
      in_range(mode == CellMode::kIrbl3D || mode == CellMode::kRbl2D, ParamField::kMode, c) &&
      in_range(obstacle_set == ObstacleSetMethod::kCiri || obstacle_set == ObstacleSetMethod::kSeparatingHalfSpaces,
               ParamField::kObstacleSet, c) &&
      in_range(ciri_max_iterations >= 1 && ciri_max_iterations <= cap::kMaxCiriIterations,
               ParamField::kCiriMaxIterations, c) &&
      non_negative(ciri_min_volume_gain, ParamField::kCiriMinVolumeGain, c) &&
      non_negative(ciri_back_extent, ParamField::kCiriBackExtent, c) &&
      non_negative(p_bar_reset_tolerance, ParamField::kPBarResetTolerance, c) &&
      in_range(p_bar_reset_tolerance <= 1.0, ParamField::kPBarResetTolerance, c) &&
      non_negative(escape_clearance, ParamField::kEscapeClearance, c) &&
      non_negative(escape_max_step, ParamField::kEscapeMaxStep, c) &&
      in_range(escape_max_step <= r_s, ParamField::kEscapeMaxStep, c) &&
      non_negative(hold_brake_lead, ParamField::kHoldBrakeLead, c) &&
      in_range(hold_brake_lead <= 2.0, ParamField::kHoldBrakeLead, c) &&
      non_negative(unmet_step_cap, ParamField::kUnmetStepCap, c) &&
      non_negative(neighbour_escape_reach, ParamField::kNeighbourEscapeReach, c) &&
      in_range(neighbour_escape_reach <= r_s, ParamField::kNeighbourEscapeReach, c) &&
      in_range(sensor_band.unlimited() || sensor_band.valid(), ParamField::kSensorBand, c);
  (void)ok;
  return c;
}

const char* to_string(ParamField f) {
  switch (f) {
    case ParamField::kNone:
      return "none";
    case ParamField::kDu:
      return "d_u";
    case ParamField::kBetaD:
      return "beta_d";
    case ParamField::kCwvdEpsilon:
      return "cwvd_epsilon";
    case ParamField::kRotationOffset:
      return "rotation_offset";
    case ParamField::kD1:
      return "d1";
    case ParamField::kD2:
      return "d2";
    case ParamField::kD3:
      return "d3";
    case ParamField::kD4:
      return "d4";
    case ParamField::kRs:
      return "r_s";
    case ParamField::kKBeta:
      return "k_beta";
    case ParamField::kKWp:
      return "k_wp";
    case ParamField::kObstacleMargin:
      return "obstacle_margin";
    case ParamField::kCiriBackExtent:
      return "ciri_back_extent";
    case ParamField::kPBarResetTolerance:
      return "p_bar_reset_tolerance";
    case ParamField::kEscapeClearance:
      return "escape_clearance";
    case ParamField::kEscapeMaxStep:
      return "escape_max_step";
    case ParamField::kHoldBrakeLead:
      return "hold_brake_lead";
    case ParamField::kUnmetStepCap:
      return "unmet_step_cap";
    case ParamField::kNeighbourEscapeReach:
      return "neighbour_escape_reach";
    case ParamField::kSensorBand:
      return "sensor_band";
    case ParamField::kDelta:
      return "delta";
    case ParamField::kSampleSpacing:
      return "sample_spacing";
    case ParamField::kMinSamples:
      return "min_samples";
    case ParamField::kCellRateHz:
      return "cell_rate_hz";
    case ParamField::kBetaSearchMin:
      return "beta_search_min";
    case ParamField::kBetaSearchMax:
      return "beta_search_max";
    case ParamField::kBetaSearchIterations:
      return "beta_search_iterations";
    case ParamField::kFovFx:
      return "fov.fx_deg";
    case ParamField::kFovFz:
      return "fov.fz_deg";
    case ParamField::kFovFa:
      return "fov.fa_deg";
    case ParamField::kMode:
      return "mode";
    case ParamField::kObstacleSet:
      return "obstacle_set";
    case ParamField::kCiriMaxIterations:
      return "ciri_max_iterations";
    case ParamField::kCiriMinVolumeGain:
      return "ciri_min_volume_gain";
  }
  return "unknown";
}

const char* to_string(ParamError e) {
  switch (e) {
    case ParamError::kOk:
      return "ok";
    case ParamError::kNotFinite:
      return "not_finite";
    case ParamError::kNegative:
      return "negative";
    case ParamError::kNotPositive:
      return "not_positive";
    case ParamError::kOutOfRange:
      return "out_of_range";
  }
  return "unknown";
}

}  // namespace irbl::cell
