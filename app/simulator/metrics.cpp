#include "metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

namespace irbl::sim {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

MetricsRecorder::MetricsRecorder(const MetricsConfig& cfg, std::vector<Vec3> goals, std::vector<double> deltas,
                                 const models::World* world)
    : cfg_(cfg), goals_(std::move(goals)), deltas_(std::move(deltas)), world_(world) {
  const std::size_t n = goals_.size();
  deltas_.resize(n, deltas_.empty() ? 0.2 : deltas_.back());
  m_.assign(n, RobotMetrics{});
  last_p_.assign(n, Vec3::Zero());
  last_v_.assign(n, Vec3::Zero());
  last_row_t_.assign(n, -kInf);
  in_obstacle_contact_.assign(n, 0);
  in_robot_contact_.assign(n * n, 0);
  rows_.reserve(4096);
}

void MetricsRecorder::record(double t_s, std::span<const RobotSample> robots) {
  const std::size_t n = std::min(robots.size(), goals_.size());
  if (!started_) t0_ = t_s;
  const double dt = started_ ? t_s - last_t_ : 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const RobotSample& s = robots[i];
    RobotMetrics& m = m_[i];
    if (started_ && !m.reached) m.l += (s.position - last_p_[i]).norm();
    if (!m.reached) m.v_max = std::max(m.v_max, s.velocity.norm());
    double a = 0.0;
    if (s.has_acceleration)
      a = s.acceleration.norm();
    else if (started_ && dt > 0.0)
      a = (s.velocity - last_v_[i]).norm() / dt;
    m.a_max = std::max(m.a_max, a);
    if (a > cfg_.acc_limit + cfg_.acc_tolerance) m.acc_ok = false;
    if (!m.reached && (s.position - goals_[i]).head<2>().norm() <= cfg_.goal_radius) {  // vertical cylinder
      m.reached = true;
      m.t = t_s - t0_;
      m.v_mean = m.t > 0.0 ? m.l / m.t : kNaN;
    }
    const double d_obs = world_ ? world_->distance(s.position) : kInf;
    m.d_obs_min = std::min(m.d_obs_min, d_obs);
    if (m.d_obs_min < deltas_[i]) m.safe = false;
    const bool obs_contact = d_obs < deltas_[i];
    if (obs_contact && !in_obstacle_contact_[i]) ++m.obstacle_collisions;
    in_obstacle_contact_[i] = obs_contact ? 1 : 0;
    for (std::size_t j = i + 1; j < n; ++j) {
      const double d = (s.position - robots[j].position).norm();
      m.d_min = std::min(m.d_min, d);
      m_[j].d_min = std::min(m_[j].d_min, d);
      const bool contact = d < deltas_[i] + deltas_[j];
      std::uint8_t& flag = in_robot_contact_[i * goals_.size() + j];
      if (contact) {
        m.safe = false;
        m_[j].safe = false;
      }
      if (contact && !flag) {
        ++m.robot_collisions;
        ++m_[j].robot_collisions;
      }
      flag = contact ? 1 : 0;
    }
    if (t_s - last_row_t_[i] >= cfg_.csv_period - 1e-9) {
      rows_.push_back({static_cast<std::uint32_t>(i), t_s, s.position, s.velocity});
      last_row_t_[i] = t_s;
    }
    last_p_[i] = s.position;
    last_v_[i] = s.velocity;
  }
  last_t_ = t_s;
  started_ = true;
}

bool MetricsRecorder::all_reached() const {
  return std::all_of(m_.begin(), m_.end(), [](const RobotMetrics& m) { return m.reached; });
}

void MetricsRecorder::set_overflows(std::size_t i, const pipeline::OverflowSnapshot& s) {
  if (i < m_.size()) m_[i].overflows = s;
}

RunSummary MetricsRecorder::summary() const { return summarize(m_); }

std::uint64_t RunSummary::overflow_total() const {
  std::uint64_t sum = 0;
  for (const std::uint64_t n : overflows) sum += n;
  return sum;
}

RunSummary summarize(std::span<const RobotMetrics> robots) {
  RunSummary s;
  s.robots = robots.size();
  if (robots.empty()) return s;
  double l = 0.0, t = 0.0, v = 0.0;
  double vmax = 0.0, dmin = kInf, dobs = kInf;
  std::size_t acc = 0, safe = 0, flown = 0;
  std::uint64_t robot_onsets = 0;
  for (const RobotMetrics& m : robots) {
    if (m.reached) ++s.reached;
    if (m.reached && m.t > 0.0) {
      ++flown;
      l += m.l;
      t += m.t;
      v += m.v_mean;
    }
    for (std::size_t c = 0; c < pipeline::kCapacityCount; ++c) s.overflows[c] += m.overflows.steps[c];
    vmax = std::max(vmax, m.v_max);
    dmin = std::min(dmin, m.d_min);
    dobs = std::min(dobs, m.d_obs_min);
    acc += m.acc_ok ? 1u : 0u;
    safe += m.safe ? 1u : 0u;
    robot_onsets += m.robot_collisions;
    s.obstacle_collisions += m.obstacle_collisions;
  }
  s.robot_collisions = robot_onsets / 2;  // each robot-robot onset is counted by both robots
  s.collisions = s.robot_collisions + s.obstacle_collisions;
  if (flown > 0) {
    const double k = static_cast<double>(flown);
    s.l = l / k;
    s.t = t / k;
    s.v_mean = v / k;
  }
  s.v_max = vmax;
  s.d_min = dmin;
  s.d_obs_min = dobs;
  const double n = static_cast<double>(robots.size());
  s.sr = {static_cast<double>(acc) / n, static_cast<double>(s.reached) / n, static_cast<double>(safe) / n};
  return s;
}

RunSummary aggregate_runs(std::span<const RunSummary> runs) {
  RunSummary out;
  if (runs.empty()) return out;
  auto mean_of = [&](double RunSummary::*f) {
    double sum = 0.0;
    std::size_t k = 0;
    for (const RunSummary& r : runs)
      if (std::isfinite(r.*f)) {
        sum += r.*f;
        ++k;
      }
    return k ? sum / static_cast<double>(k) : kNaN;
  };
  out.l = mean_of(&RunSummary::l);
  out.t = mean_of(&RunSummary::t);
  out.v_mean = mean_of(&RunSummary::v_mean);
  out.v_max = mean_of(&RunSummary::v_max);
  out.d_min = mean_of(&RunSummary::d_min);
  out.d_obs_min = mean_of(&RunSummary::d_obs_min);
  for (const RunSummary& r : runs) {
    for (std::size_t k = 0; k < 3; ++k) out.sr[k] += r.sr[k] / static_cast<double>(runs.size());
    out.collisions += r.collisions;
    out.robot_collisions += r.robot_collisions;
    out.obstacle_collisions += r.obstacle_collisions;
    for (std::size_t c = 0; c < pipeline::kCapacityCount; ++c) out.overflows[c] += r.overflows[c];
    out.robots += r.robots;
    out.reached += r.reached;
  }
  return out;
}

namespace {
using Json = nlohmann::ordered_json;
Json num(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }
template <typename Array>
Json overflow_object(const Array& steps) {
  Json o = Json::object();
  for (std::size_t c = 0; c < pipeline::kCapacityCount; ++c) {
    o[pipeline::to_string(static_cast<pipeline::Capacity>(c))] = static_cast<std::uint64_t>(steps[c]);
  }
  return o;
}
}  // namespace

std::string metrics_json(const RunInfo& info, const MetricsConfig& cfg, std::span<const RobotMetrics> robots,
                         const RunSummary& s) {
  Json j;
  j["scenario"] = info.scenario;
  j["method"] = info.method;
  j["robots"] = info.robots;
  j["fov"] = Json::array({info.fov_deg[0], info.fov_deg[1], info.fov_deg[2]});
  j["delta"] = info.delta;
  j["tau"] = num(info.tau);
  j["seed"] = info.seed;
  j["wall_s"] = info.include_wall_time ? num(info.wall_s) : Json(nullptr);
  j["sim_s"] = num(info.sim_s);
  j["realtime_factor"] = info.include_wall_time && info.wall_s > 0.0 ? num(info.sim_s / info.wall_s) : Json(nullptr);
  j["goal_radius"] = cfg.goal_radius;
  j["acc_limit"] = cfg.acc_limit;
  j["acc_tolerance"] = cfg.acc_tolerance;
  j["sensing"] = {{"lidar_mount", info.lidar_mount},
                  {"perfect", info.perfect_sensing},
                  {"band_deg", std::isfinite(info.band_deg[0]) && std::isfinite(info.band_deg[1])
                                   ? Json::array({info.band_deg[0], info.band_deg[1]})
                                   : Json(nullptr)}};
  Json per = Json::array();
  for (const RobotMetrics& m : robots) {
    per.push_back({{"l", num(m.l)},
                   {"t", num(m.t)},
                   {"v_mean", num(m.v_mean)},
                   {"v_max", num(m.v_max)},
                   {"d_min", num(m.d_min)},
                   {"d_obs_min", num(m.d_obs_min)},
                   {"reached", m.reached},
                   {"acc_ok", m.acc_ok},
                   {"safe", m.safe},
                   {"a_max", num(m.a_max)},
                   {"robot_collisions", m.robot_collisions},
                   {"obstacle_collisions", m.obstacle_collisions},
                   {"overflows", overflow_object(m.overflows.steps)}});
  }
  j["per_robot"] = per;
  j["summary"] = {{"l", num(s.l)},
                  {"t", num(s.t)},
                  {"v_mean", num(s.v_mean)},
                  {"v_max", num(s.v_max)},
                  {"d_min", num(s.d_min)},
                  {"d_obs_min", num(s.d_obs_min)},
                  {"sr", Json::array({s.sr[0], s.sr[1], s.sr[2]})},
                  {"collisions", s.collisions},
                  {"robot_collisions", s.robot_collisions},
                  {"obstacle_collisions", s.obstacle_collisions},
                  {"reached", s.reached},
                  {"overflows", overflow_object(s.overflows)}};
  return j.dump(2) + "\n";
}

bool write_text_file(const std::string& path, const std::string& text, std::string* error) {
  std::ofstream f(path, std::ios::binary);
  if (!f) {
    if (error) *error = "cannot open " + path;
    return false;
  }
  f << text;
  if (!f && error) *error = "write failed: " + path;
  return static_cast<bool>(f);
}

std::string trajectories_csv(std::span<const TrajectoryRow> rows) {
  std::string out = "robot,t,x,y,z,vx,vy,vz,speed\n";
  out.reserve(out.size() + rows.size() * 64);
  char line[256];
  for (const TrajectoryRow& r : rows) {
    const int len = std::snprintf(line, sizeof line, "%u,%.3f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n", r.robot, r.t,
                                  r.p.x(), r.p.y(), r.p.z(), r.v.x(), r.v.y(), r.v.z(), r.v.norm());
    if (len > 0) out.append(line, static_cast<std::size_t>(std::min(len, static_cast<int>(sizeof line) - 1)));
  }
  return out;
}

}  // namespace irbl::sim
