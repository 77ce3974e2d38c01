#include "lidar_synth.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include "irbl/hal/livox/packet_encoder.hpp"
#include "irbl/hal/livox/protocol.hpp"
#include "irbl/hal/replay/pcap_file.hpp"
#include "irbl/models/lidar_sim.hpp"
#include "irbl/models/world.hpp"
#include "smooth_trajectory.hpp"
#include "trajectory_csv.hpp"

namespace irbl::app {

namespace lv = hal::livox;

void default_endpoints(SynthConfig& cfg) {
  for (hal::replay::UdpEndpoints* ep : {&cfg.point_ep, &cfg.imu_ep}) {
    ep->src_mac = {0x02, 0, 0, 0, 0, 0x0c};
    ep->dst_mac = {0x02, 0, 0, 0, 0, 0x05};
    ep->src_ip = 0xC0A8010C;  // 192.168.1.12
    ep->dst_ip = 0xC0A80105;  // 192.168.1.5
  }
  cfg.point_ep.src_port = lv::kLidarPointPort;
  cfg.point_ep.dst_port = lv::kHostPointPort;
  cfg.imu_ep.src_port = lv::kLidarImuPort;
  cfg.imu_ep.dst_port = lv::kHostImuPort;
}

namespace {

struct Record {
  std::int64_t t_ns;  // send time, trajectory clock
  std::uint32_t order;
  std::vector<std::uint8_t> frame;
};

std::string ip_text(std::uint32_t ip) {
  char b[20];
  std::snprintf(b, sizeof b, "%u.%u.%u.%u", ip >> 24, (ip >> 16) & 255, (ip >> 8) & 255, ip & 255);
  return b;
}

}  // namespace

bool synthesize(const SynthConfig& cfg, SynthResult* res, std::string* error) {
  models::World world;
  if (!world.load(cfg.world_path, error)) return false;
  if (!world.indexed()) world.build_index();
  Trajectory traj;
  if (!traj.load(cfg.trajectory_path, error)) return false;
  SmoothTrajectory smooth;
  if (!smooth.build(traj, error)) return false;
  if (cfg.points_per_second <= 0 || cfg.imu_rate_hz <= 0) {
    if (error) *error = "rates must be positive";
    return false;
  }
  models::LidarConfig lc;
  lc.points_per_second = cfg.points_per_second;
  lc.perfect = cfg.perfect;
  lc.seed = cfg.seed;
  models::LidarSim sim(lc);
  auto scan = std::make_unique<models::LidarScan>();
  const std::int64_t ray_ns = static_cast<std::int64_t>(std::llround(1e9 / cfg.points_per_second));
  const std::size_t rays = sim.rays_per_frame();
  const std::int64_t period = sim.frame_period_ns();
  if (ray_ns % 100 != 0 || static_cast<std::int64_t>(rays) * ray_ns != period) {
    if (error) *error = "points_per_second must give a whole number of 0.1 us per ray and of rays per frame";
    return false;
  }
  *res = SynthResult{};
  std::vector<Record> out;
  std::uint32_t order = 0;
  std::uint16_t udp_point = 0, udp_imu = 0, ip_id = 0;
  std::vector<std::uint8_t> frame_buf(lv::kMaxPacketSize + hal::replay::kUdpFrameOverhead);
  std::array<std::uint8_t, lv::kMaxPacketSize> pkt{};
  std::map<std::int64_t, std::uint64_t> per_window;  // sensor-time 100 ms window -> points

  auto emit = [&](const hal::replay::UdpEndpoints& ep, std::int64_t t_send, std::size_t len) {
    const std::size_t n = hal::replay::build_udp_frame(ep, ip_id++, std::span<const std::uint8_t>(pkt.data(), len), frame_buf);
    out.push_back({t_send, order++, std::vector<std::uint8_t>(frame_buf.begin(), frame_buf.begin() + static_cast<std::ptrdiff_t>(n))});
  };

  // Point stream: every ray of the pattern, 96 per packet, equally spaced (A2/A3). udp_cnt is
  // +1 per packet and 0 again in the packet that holds a 100 ms frame's first ray (A2: "reset
  // to 0 at start of a frame"); packets run on across frames.
  std::vector<lv::CartesianHighRaw> pending;
  std::int64_t pending_t0 = 0;
  bool pending_starts_frame = false;
  auto flush_points = [&]() {
    if (pending.empty()) return;
    lv::EncodeHeader h;
    h.timestamp_ns = static_cast<std::uint64_t>(pending_t0 + cfg.sensor_boot_ns);
    // time_interval = n * ray spacing, so t_i = ts + i * interval / n is every ray's own time
    // (the parser's per-point formula, not A2's "last minus first" wording).
    h.time_interval = static_cast<std::uint16_t>(static_cast<std::int64_t>(pending.size()) * ray_ns / lv::kTimeIntervalUnitNs);
    udp_point = pending_starts_frame ? std::uint16_t{0} : static_cast<std::uint16_t>(udp_point + 1);
    pending_starts_frame = false;
    h.udp_cnt = udp_point;
    h.write_crc = cfg.crc;
    const std::size_t len = lv::encode_cartesian_high(h, pending, pkt);
    emit(cfg.point_ep, pending_t0 + static_cast<std::int64_t>(pending.size()) * ray_ns, len);
    ++res->point_packets;
    pending.clear();
  };

  const std::int64_t t0 = static_cast<std::int64_t>(std::llround(traj.t_begin() * 1e9));
  const std::int64_t t1 = static_cast<std::int64_t>(std::llround(traj.t_end() * 1e9));
  std::vector<lv::CartesianHighRaw> rays_of_frame(rays);
  for (std::int64_t tf = t0; tf + period <= t1 + 1; tf += period) {
    const TrajectorySample s = traj.at(static_cast<double>(tf) * 1e-9);
    if (sim.scan(world, s.p, s.q, {}, tf, scan.get()) != models::LidarStatus::kOk) {
      if (error) *error = "LiDAR simulation failed (bad pose or too many rays)";
      return false;
    }
    std::fill(rays_of_frame.begin(), rays_of_frame.end(), lv::CartesianHighRaw{});
    for (std::size_t i = 0; i < scan->size; ++i) {
      const auto& sp = scan->sensor[i];
      const std::size_t k = static_cast<std::size_t>((sp.t_ns - tf + ray_ns / 2) / ray_ns);
      const auto refl = static_cast<std::uint8_t>(std::clamp(std::lround(sp.reflectivity), 0L, 255L));
      rays_of_frame[std::min(k, rays - 1)] = lv::to_cartesian_high(sp.p.x(), sp.p.y(), sp.p.z(), refl, 0);
    }
    for (std::size_t k = 0; k < rays; ++k) {
      const std::int64_t t = tf + static_cast<std::int64_t>(k) * ray_ns;
      if (pending.empty()) pending_t0 = t;
      if (k == 0) pending_starts_frame = true;
      const lv::CartesianHighRaw& r = rays_of_frame[k];
      pending.push_back(r);
      if (r.x != 0 || r.y != 0 || r.z != 0) {
        res->truth.add_mm(r.x, r.y, r.z);
        ++per_window[(t + cfg.sensor_boot_ns) / period * period];
      }
      if (pending.size() == lv::kPointsPerPacket) flush_points();
    }
    res->rays += rays;
    ++res->frames;
  }
  flush_points();

  // IMU stream (A3 record), from the smooth trajectory's analytic derivatives: body rates, and
  // the specific force (acceleration minus gravity) in the body frame. IMU packets have no
  // frames: their udp_cnt runs on.
  const std::int64_t imu_dt = static_cast<std::int64_t>(std::llround(1e9 / cfg.imu_rate_hz));
  for (std::int64_t t = t0; t <= t1; t += imu_dt) {
    const SmoothState st = smooth.at(static_cast<double>(t) * 1e-9);
    const Eigen::Vector3d& w = st.w_body;
    const Eigen::Vector3d f = st.q.conjugate() * (st.a + Eigen::Vector3d(0, 0, lv::kStandardGravity));
    lv::ImuRaw imu;
    for (int k = 0; k < 3; ++k) {
      imu.gyro[static_cast<std::size_t>(k)] = static_cast<float>(std::isfinite(w[k]) ? w[k] : 0.0);
      imu.accel_g[static_cast<std::size_t>(k)] = static_cast<float>(f[k] / lv::kStandardGravity);
    }
    lv::EncodeHeader hd;
    hd.timestamp_ns = static_cast<std::uint64_t>(t + cfg.sensor_boot_ns);
    hd.udp_cnt = udp_imu++;
    hd.write_crc = cfg.crc;
    emit(cfg.imu_ep, t, lv::encode_imu(hd, imu, pkt));
    ++res->imu_packets;
  }

  std::stable_sort(out.begin(), out.end(), [](const Record& x, const Record& y) {
    return x.t_ns != y.t_ns ? x.t_ns < y.t_ns : x.order < y.order;
  });
  hal::replay::PcapWriter w;
  if (!w.open(cfg.out_path, error)) return false;
  for (const Record& r : out) w.write(cfg.pcap_epoch_ns + r.t_ns, r.frame);
  w.close();
  res->first_record_ns = out.empty() ? 0 : cfg.pcap_epoch_ns + out.front().t_ns;
  res->last_record_ns = out.empty() ? 0 : cfg.pcap_epoch_ns + out.back().t_ns;

  nlohmann::json j;
  j["format"] = "irbl-livox-truth";
  j["version"] = 1;
  j["capture"] = cfg.out_path.substr(cfg.out_path.find_last_of('/') + 1);
  j["points"] = res->truth.count;
  j["sum_x_mm"] = res->truth.sum_x_mm;
  j["sum_y_mm"] = res->truth.sum_y_mm;
  j["sum_z_mm"] = res->truth.sum_z_mm;
  char fnv[24];
  std::snprintf(fnv, sizeof fnv, "0x%016llx", static_cast<unsigned long long>(res->truth.fnv1a));
  j["fnv1a"] = fnv;
  j["rays"] = res->rays;
  j["point_packets"] = res->point_packets;
  j["imu_packets"] = res->imu_packets;
  j["points_per_second"] = cfg.points_per_second;
  j["imu_rate_hz"] = cfg.imu_rate_hz;
  j["sensor_boot_ns"] = cfg.sensor_boot_ns;
  j["pcap_epoch_ns"] = cfg.pcap_epoch_ns;
  j["first_record_ns"] = res->first_record_ns;
  j["last_record_ns"] = res->last_record_ns;
  j["crc"] = cfg.crc;
  j["sensor_ip"] = ip_text(cfg.point_ep.src_ip);
  j["host_ip"] = ip_text(cfg.point_ep.dst_ip);
  j["point_port"] = cfg.point_ep.dst_port;
  j["imu_port"] = cfg.imu_ep.dst_port;
  nlohmann::json windows = nlohmann::json::array();
  for (const auto& [start, n] : per_window) windows.push_back({{"sensor_start_ns", start}, {"points", n}});
  j["windows"] = windows;
  nlohmann::json tr = nlohmann::json::array();
  for (const TrajectorySample& s : traj.samples())
    tr.push_back({s.t, s.p.x(), s.p.y(), s.p.z(), s.q.w(), s.q.x(), s.q.y(), s.q.z()});
  j["trajectory"] = tr;
  const std::string truth = cfg.truth_path.empty() ? cfg.out_path + ".truth.json" : cfg.truth_path;
  std::ofstream tf(truth);
  tf << j.dump(1) << "\n";
  if (!tf) {
    if (error) *error = "cannot write " + truth;
    return false;
  }
  return true;
}

}  // namespace irbl::app
