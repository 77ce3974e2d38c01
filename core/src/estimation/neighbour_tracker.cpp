#include "irbl/estimation/neighbour_tracker.hpp"

#include <algorithm>
#include <cmath>

namespace irbl::estimation {

void NeighbourTracker::predict(NeighbourTrack& tr, double t) const {
  const double dt = t - tr.t;
  if (!(dt > 0.0)) return;
  const double q = cfg_.accel_noise * cfg_.accel_noise;
  // P' = F P F^T + Q with F = [1 dt; 0 1].
  const double pp = tr.P_pp + 2.0 * dt * tr.P_pv + dt * dt * tr.P_vv + q * dt * dt * dt / 3.0;
  const double pv = tr.P_pv + dt * tr.P_vv + q * dt * dt / 2.0;
  const double vv = tr.P_vv + q * dt;
  tr.p += dt * tr.v;
  tr.P_pp = pp;
  tr.P_pv = pv;
  tr.P_vv = vv;
  tr.t = t;
}

namespace {
/// Elevation of a sphere's centre in the sensor frame and its angular radius; false when the
/// sensor is inside it (nothing is "hidden" around the sensor).
bool sphere_elevation(const SensorCoverage& cov, const Vec3& c, double r, double* elevation, double* half_angle) {
  const Vec3 d = cov.q_ws.conjugate() * (c - cov.origin);
  const double dist = d.norm();
  if (!(dist > r) || !std::isfinite(dist)) return false;
  *elevation = std::asin(std::clamp(d.z() / dist, -1.0, 1.0));
  *half_angle = std::asin(r / dist);
  return true;
}
}  // namespace

bool SensorCoverage::hides(const Vec3& c, double r) const {
  double e = 0.0, h = 0.0;
  return sphere_elevation(*this, c, r, &e, &h) && (e + h < elevation_min_rad || e - h > elevation_max_rad);
}

HiddenSide SensorCoverage::out_of_window(const Vec3& c, double r) const {
  double e = 0.0, h = 0.0;
  if (!sphere_elevation(*this, c, r, &e, &h)) return HiddenSide::kNone;
  if (e - 0.5 * h < elevation_min_rad) return HiddenSide::kBelow;
  if (e + 0.5 * h > elevation_max_rad) return HiddenSide::kAbove;
  return HiddenSide::kNone;
}

TrackerStatus NeighbourTracker::update(double t_s, std::span<const MarkerDetection> detections,
                                       const SensorCoverage& coverage, double neighbour_radius) {
  if (!std::isfinite(t_s) || t_s < last_t_) return TrackerStatus::kBadInput;
  last_t_ = t_s;
  unseen_range_ = kNoUnseen;
  TrackerStatus status = TrackerStatus::kOk;
  const double R = cfg_.meas_sigma * cfg_.meas_sigma;

  for (NeighbourTrack& tr : tracks_) predict(tr, t_s);

  // Gate every (track, detection) pair.
  pairs_.clear();
  const std::size_t nd = std::min(detections.size(), cap::kMaxMarkerDetections);
  for (std::size_t j = nd; j < detections.size(); ++j) {  // beyond one frame's worth: not tracked, not forgotten
    status = TrackerStatus::kOverCapacity;
    const double r = (detections[j].position - coverage.origin).norm();
    if (r < unseen_range_) unseen_range_ = r;
  }
  bool det_used[cap::kMaxMarkerDetections] = {};
  bool det_valid[cap::kMaxMarkerDetections] = {};
  for (std::size_t j = 0; j < nd; ++j) {
    det_valid[j] = detections[j].position.allFinite();
    if (!det_valid[j]) status = TrackerStatus::kBadInput;  // reported over kOverCapacity
  }
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    const double S = tracks_[i].P_pp + R;
    for (std::size_t j = 0; j < nd; ++j) {
      if (!det_valid[j]) continue;
      const double e2 = (detections[j].position - tracks_[i].p).squaredNorm();
      const double d2 = e2 / S;
      if (d2 <= cfg_.gate_chi2 && e2 <= cfg_.gate_max_dist * cfg_.gate_max_dist)
        (void)pairs_.push_back({d2, static_cast<std::uint16_t>(i), static_cast<std::uint16_t>(j)});
    }
  }
  std::sort(pairs_.begin(), pairs_.end(), [](const Pair& a, const Pair& b) { return a.d2 < b.d2; });

  // Greedy association + Kalman update.
  bool track_used[cap::kMaxNeighbours] = {};
  for (const Pair& pr : pairs_) {
    if (track_used[pr.track] || det_used[pr.det]) continue;
    track_used[pr.track] = true;
    det_used[pr.det] = true;
    NeighbourTrack& tr = tracks_[pr.track];
    const double S = tr.P_pp + R;
    const double k0 = tr.P_pp / S;
    const double k1 = tr.P_pv / S;
    const Vec3 y = detections[pr.det].position - tr.p;
    tr.p += k0 * y;
    tr.v += k1 * y;
    const double pp = (1.0 - k0) * tr.P_pp;
    const double pv = (1.0 - k0) * tr.P_pv;
    const double vv = tr.P_vv - k1 * tr.P_pv;
    tr.P_pp = pp;
    tr.P_pv = pv;
    tr.P_vv = vv;
    tr.last_update = t_s;
    ++tr.hits;
    tr.misses = 0;
    tr.hidden = HiddenSide::kNone;
    if (tr.hits >= cfg_.confirm_hits) tr.confirmed = true;
  }

  // Misses and deletion (swap_erase: walk backwards so indices stay valid).
  for (std::size_t k = tracks_.size(); k-- > 0;) {
    NeighbourTrack& tr = tracks_[k];
    if (track_used[k]) continue;
    ++tr.misses;
    const bool drop_tentative = !tr.confirmed && tr.misses > cfg_.max_tentative_misses;
    const bool coasting = cfg_.max_blind_coast_s > cfg_.max_coast_s && tr.confirmed;
    tr.hidden = coasting ? coverage.out_of_window(tr.p, neighbour_radius) : HiddenSide::kNone;
    const bool blind = tr.hidden != HiddenSide::kNone;
    // A track lost to the blind region: its last detections saw only the part of the marker inside
    // the window (biased toward it), so their vertical velocity is not trusted; the horizontal one
    // is kept only when configured.
    if (blind) {
      tr.v.z() = 0.0;
      if (!cfg_.blind_coast_horizontal_velocity) tr.v.setZero();
    }
    double limit = blind ? cfg_.max_blind_coast_s : cfg_.max_coast_s;
    if (blind && (tr.p - coverage.origin).head<2>().squaredNorm() < cfg_.blind_keep_radius * cfg_.blind_keep_radius)
      limit = std::max(limit, cfg_.max_blind_keep_s);
    const bool drop_stale = t_s - tr.last_update > limit;
    if (drop_tentative || drop_stale) (void)tracks_.swap_erase(k);
  }

  // Births.
  for (std::size_t j = 0; j < nd; ++j) {
    if (det_used[j] || !det_valid[j]) continue;
    bool near_track = false;
    for (const NeighbourTrack& other : tracks_)
      near_track = near_track || (other.p - detections[j].position).squaredNorm() < cfg_.birth_exclusion * cfg_.birth_exclusion;
    if (near_track) continue;
    NeighbourTrack tr;
    tr.id = next_id_;
    tr.p = detections[j].position;
    tr.v = Vec3::Zero();
    tr.P_pp = R;
    tr.P_pv = 0.0;
    tr.P_vv = cfg_.init_vel_sigma * cfg_.init_vel_sigma;
    tr.t = t_s;
    tr.last_update = t_s;
    tr.hits = 1;
    tr.confirmed = cfg_.confirm_hits <= 1;
    if (tracks_.full()) {
      // Keep the nearest robots: evict the farthest track for a nearer detection, else refuse it.
      status = TrackerStatus::kOverCapacity;
      std::size_t far = 0;
      double far_d2 = -1.0;
      for (std::size_t k = 0; k < tracks_.size(); ++k) {
        const double d2 = (tracks_[k].p - coverage.origin).squaredNorm();
        if (d2 > far_d2) {
          far_d2 = d2;
          far = k;
        }
      }
      const double det_d2 = (tr.p - coverage.origin).squaredNorm();
      if (!(far_d2 > det_d2)) {
        unseen_range_ = std::min(unseen_range_, std::sqrt(det_d2));
        continue;
      }
      unseen_range_ = std::min(unseen_range_, std::sqrt(far_d2));
      tracks_[far] = tr;
    } else {
      (void)tracks_.push_back(tr);
    }
    ++next_id_;
  }
  return status;
}

void NeighbourTracker::estimates(double t_s, NeighbourEstimates* out) const {
  out->clear();
  for (const NeighbourTrack& tr : tracks_) {
    if (!tr.confirmed) continue;
    NeighbourTrack x = tr;
    predict(x, t_s);
    (void)out->push_back({x.id, x.p, x.v, std::sqrt(std::max(0.0, x.P_pp)), x.hidden, std::max(0.0, t_s - x.last_update)});
  }
}

}  // namespace irbl::estimation
