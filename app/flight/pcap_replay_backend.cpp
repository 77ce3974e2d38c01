#include "pcap_replay_backend.hpp"

#include <array>
#include <atomic>
#include <chrono>
#include <thread>

#include "irbl/hal/replay/livox_pcap_replay.hpp"
#include "irbl/hal/replay/udp_frame.hpp"
#include "trajectory_csv.hpp"

namespace irbl::app {
namespace {

/// Odometry from the ground-truth trajectory at the replay's capture time (one per reader).
class TrajectoryOdometry final : public hal::OdometrySource {
 public:
  TrajectoryOdometry(const Trajectory& traj, const hal::Clock& clock, const std::atomic<std::int64_t>& start)
      : traj_(traj), clock_(clock), start_(start) {}
  bool poll(hal::OdometrySample& out) override {
    const std::int64_t s = start_.load(std::memory_order_acquire);
    if (s == 0) return false;
    const std::int64_t now = clock_.now_ns();
    const double t = traj_.t_begin() + 1e-9 * static_cast<double>(now - s);
    constexpr double h = 0.01;
    const TrajectorySample a = traj_.at(t - h), b = traj_.at(t), c = traj_.at(t + h);
    out.stamp_ns = now;
    out.position = b.p;
    out.attitude = b.q;
    out.velocity = (c.p - a.p) / (2 * h);
    last_.store(now, std::memory_order_release);
    return true;
  }
  [[nodiscard]] std::int64_t last_sample_ns() const override { return last_.load(std::memory_order_acquire); }

 private:
  const Trajectory& traj_;
  const hal::Clock& clock_;
  const std::atomic<std::int64_t>& start_;
  std::atomic<std::int64_t> last_{0};
};

class PcapReplayBackend final : public FlightBackend {
 public:
  PcapReplayBackend(Trajectory traj, const hal::Clock& clock) : traj_(std::move(traj)), clock_(clock) {
    for (std::size_t i = 0; i < kOdometryReaders; ++i)
      odom_[i] = std::make_unique<TrajectoryOdometry>(traj_, clock_, start_ns_);
    const TrajectorySample s = traj_.at(traj_.t_begin()), g = traj_.at(traj_.t_end());
    mission_.start = s.p;
    mission_.goal = g.p;
    // As the sim backend: a 100 m x 100 m global map centred between start and goal, 1 m below ground.
    mission_.global_map_origin = Vec3(0.5 * (s.p.x() + g.p.x()) - 50.0, 0.5 * (s.p.y() + g.p.y()) - 50.0, -1.0);
    mission_.external_neighbours = true;  // one robot's capture: nobody else to see
  }
  ~PcapReplayBackend() override { stop(); }

  bool open(const hal::replay::LivoxReplayConfig& cfg, std::string& err) { return replay_.open(cfg, &err); }

  [[nodiscard]] const char* name() const override { return "replay"; }
  [[nodiscard]] const char* vehicle() const override { return "none"; }
  [[nodiscard]] FlightMission mission() const override { return mission_; }
  hal::LidarSource& lidar() override { return replay_; }
  hal::OdometrySource& odometry(std::size_t reader) override { return *odom_[reader % kOdometryReaders]; }

  void start() override {
    if (running_.exchange(true)) return;
    const std::int64_t t0 = clock_.now_ns();
    replay_.map_first_record_to(t0);
    start_ns_.store(t0, std::memory_order_release);
    // Pump thread: reads the capture up to the current capture time every 2 ms (1x).
    pump_ = std::thread([this, t0] {
      while (running_.load(std::memory_order_acquire)) {
        if (!replay_.pump_paced(clock_.now_ns() - t0, 1.0)) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
      done_.store(true, std::memory_order_release);
    });
  }
  void stop() override {
    running_.store(false, std::memory_order_release);
    if (pump_.joinable()) pump_.join();
  }
  [[nodiscard]] bool finished() const override { return done_.load(std::memory_order_acquire); }

  void report(nlohmann::json& rep) const override {
    // Read after stop(): the pump thread has ended.
    const auto& d = replay_.decoder();
    const auto& a = replay_.assembler();
    const auto& c = replay_.counters();
    rep["replay"] = {{"records", c.records},
                     {"not_udp", c.not_udp},
                     {"other_port", c.other_port},
                     {"foreign_sensor", c.foreign_sensor},
                     {"capture_seconds", 1e-9 * static_cast<double>(replay_.clock().now_ns())},
                     {"finished", finished()},
                     {"parser", {{"accepted", d.accepted}, {"points", d.points}, {"imu_records", d.imu_records},
                                 {"bad_length", d.bad_length}, {"bad_crc", d.bad_crc}, {"bad_timestamp", d.bad_timestamp}, {"zero_crc", d.zero_crc},
                                 {"unknown_type", d.unknown_type}, {"bad_dot_num", d.bad_dot_num},
                                 {"out_of_order", d.out_of_order}, {"gaps", d.gaps}, {"lost_packets", d.lost_packets}}},
                     {"assembler", {{"frames", a.frames_published}, {"superseded", a.frames_superseded},
                                    {"points_no_return", a.points_no_return}, {"points_late", a.points_late},
                                    {"points_no_buffer", a.points_no_buffer}, {"points_frame_full", a.points_frame_full}}}};
    rep["trajectory"] = {{"samples", traj_.samples().size()}, {"t_begin", traj_.t_begin()}, {"t_end", traj_.t_end()}};
  }

 private:
  Trajectory traj_;
  const hal::Clock& clock_;
  hal::replay::LivoxPcapReplay replay_;
  std::atomic<std::int64_t> start_ns_{0};
  std::array<std::unique_ptr<TrajectoryOdometry>, kOdometryReaders> odom_;
  FlightMission mission_;
  std::atomic<bool> running_{false}, done_{false};
  std::thread pump_;
};

}  // namespace

std::unique_ptr<FlightBackend> make_pcap_replay_backend(const PcapReplayOptions& opt, const hal::Clock& clock,
                                                        std::string& err) {
  if (opt.lidar_pcap.empty() || opt.trajectory.empty()) {
    err = "--hal replay needs --lidar FILE.pcap and --trajectory FILE.csv";
    return nullptr;
  }
  Trajectory traj;
  if (!traj.load(opt.trajectory, &err)) return nullptr;
  hal::replay::LivoxReplayConfig cfg;
  cfg.path = opt.lidar_pcap;
  cfg.crc = opt.require_crc ? hal::livox::CrcMode::kRequire : hal::livox::CrcMode::kAllowZero;
  if (!opt.sensor_ip.empty() && !hal::replay::parse_ipv4(opt.sensor_ip.c_str(), cfg.sensor_ip)) {
    err = "bad --sensor-ip " + opt.sensor_ip;
    return nullptr;
  }
  auto b = std::make_unique<PcapReplayBackend>(std::move(traj), clock);
  if (!b->open(cfg, err)) return nullptr;
  return b;
}

}  // namespace irbl::app
