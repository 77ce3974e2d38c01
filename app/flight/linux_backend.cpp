#include "linux_backend.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <thread>

#include "irbl/hal/linux/dronecan_esc_bus.hpp"
#include "irbl/hal/linux/socketcan_transport.hpp"
#include "irbl/hal/linux/udp_odometry_source.hpp"
#include "irbl/support/triple_buffer.hpp"
#include "inline_esc_bus.hpp"  // the bus I/O inline in the attitude group (linux_backend.hpp: the measurement)
#include "lidar_link.hpp"

namespace irbl::app {
namespace {

namespace lx = hal::linux_backend;

/// One odometry reader per rate group, fed by the odometry thread.
class OdometryFanout final : public hal::OdometrySource {
 public:
  bool poll(hal::OdometrySample& out) override {
    if (!buf_.update()) return false;
    out = buf_.read();
    return true;
  }
  [[nodiscard]] std::int64_t last_sample_ns() const override { return last_ns_.load(std::memory_order_acquire); }
  void publish(const hal::OdometrySample& s) {
    buf_.write_slot() = s;
    buf_.publish();
    last_ns_.store(s.stamp_ns, std::memory_order_release);
  }

 private:
  TripleBuffer<hal::OdometrySample> buf_;
  std::atomic<std::int64_t> last_ns_{0};
};

/// "unsigned 3, bad_mac 1" over the refused verdicts that occurred.
std::string auth_summary(const lx::UdpOdometryCounters& c) {
  using hal::odometry_udp::AuthVerdict;
  std::string s;
  for (std::size_t v = 1; v < c.auth.size(); ++v) {
    if (c.auth[v] == 0) continue;
    if (!s.empty()) s += ", ";
    s += hal::odometry_udp::to_string(static_cast<AuthVerdict>(v));
    s += " ";
    s += std::to_string(c.auth[v]);
  }
  return s;
}

class LinuxBackend final : public FlightBackend {
 public:
  LinuxBackend(const hal::Clock& clock, const LinuxBackendOptions& opt) : clock_(clock), opt_(opt) {}
  ~LinuxBackend() override { stop(); }

  bool init(const FlightConfig& fc, std::string& err) {
    // ---- LiDAR: control client (configure the sensor), then the receiver -------------------------
    LidarLink link;
    if (const std::string e = lidar_link_from_config(fc, link); !e.empty()) {
      err = e;
      return false;
    }
    if (opt_.setup_lidar) {
      std::string msg;
      const lx::ControlError e = bring_up_lidar(link, discovered_, msg);
      if (e != lx::ControlError::kOk) {
        err = "LiDAR " + fc.lidar.sensor_ip + ": " + lx::to_string(e) + (msg.empty() ? "" : ": " + msg) +
              " (check the cable, lidar.host_ip on the LiDAR port, lidar.discovery_timeout_s, or run irbl-flight "
              "--preflight)";
        return false;
      }
    }
    receiver_ = std::make_unique<lx::LivoxReceiver>();
    if (std::string m; !receiver_->open(link.receiver, clock_, &m)) {
      err = "LiDAR receiver: " + m;
      return false;
    }

    // ---- odometry: wait for the first accepted estimate (it places the global map) ------------
    const OdometryConfig& od = opt_.odometry;
    lx::UdpOdometryConfig oc;
    oc.bind_ip = od.bind_ip;
    oc.port = od.port;
    oc.source_ip = od.source_ip;
    oc.source_port = od.source_port;
    oc.key_file = od.key_file;
    odom_ = std::make_unique<lx::UdpOdometrySource>(oc, clock_);
    if (!odom_->open_error().empty()) {
      err = "odometry: " + odom_->open_error() +
            (odom_->key_error() != lx::KeyFileError::kOk ? " (odometry.key_file)" : "");
      return false;
    }
    hal::OdometrySample first;
    const auto until = std::chrono::steady_clock::now() +
                       std::chrono::milliseconds(static_cast<int>(opt_.first_odometry_timeout_s * 1000.0));
    bool got = false;
    while (!got && std::chrono::steady_clock::now() < until) {
      got = odom_->poll(first);
      if (!got) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (!got) {
      const lx::UdpOdometryCounters& c = odom_->counters();
      err = "odometry: no valid message on " + od.bind_ip + ":" + std::to_string(od.port) + " within " +
            std::to_string(opt_.first_odometry_timeout_s) + " s (is the odometry process running?)";
      if (c.foreign_source + c.wrong_port > 0) {
        // Appended piecewise: GCC 12's -Wrestrict misfires on a literal + std::string rvalue at -O3.
        err += "; ";
        err += std::to_string(c.foreign_source + c.wrong_port);
        err += " datagrams from another sender than ";
        err += od.source_ip;
        if (od.source_port != 0) {
          err += ":";
          err += std::to_string(od.source_port);
        }
        err += " dropped";
      }
      if (const std::string refused = auth_summary(c); !refused.empty()) {
        err += "; refused by odometry.key_file: " + refused;
      }
      return false;
    }
    for (auto& ch : fanout_) ch.publish(first);
    mission_.start = first.position;
    mission_.goal = opt_.goal;
    mission_.global_map_origin = Vec3(0.5 * (first.position.x() + opt_.goal.x()) - 50.0,
                                      0.5 * (first.position.y() + opt_.goal.y()) - 50.0, first.position.z() - 3.0);

    // ---- ESC bus: DroneCAN over SocketCAN ------------------------------------------------------
    if (!hal::SocketCanTransport::kernel_has_can()) {
      err = "ESC bus " + fc.esc.interface + ": this kernel has no SocketCAN (PF_CAN unsupported)";
      return false;
    }
    hal::DroneCanEscBusConfig bc;
    bc.motor_count = static_cast<std::uint8_t>(fc.esc.motor_count);
    bc.node_id = static_cast<std::uint8_t>(fc.esc.node_id);
    for (std::size_t m = 0; m < std::min(bc.esc_index.size(), fc.esc.esc_index.size()); ++m) {
      bc.esc_index[m] = static_cast<std::uint8_t>(fc.esc.esc_index[m]);  // [0, 19]: validated with the config
    }
    std::array<hal::SocketCanFilter, 3> kf{};
    {
      hal::SocketCanTransport probe(fc.esc.interface.c_str(), {});
      hal::DroneCanEscBus tmp(probe, bc);
      const auto f = tmp.filters();
      for (std::size_t i = 0; i < f.size(); ++i) kf[i] = {f[i].id, f[i].mask};
    }
    can_ = std::make_unique<hal::SocketCanTransport>(fc.esc.interface.c_str(), kf);
    bus_ = std::make_unique<hal::DroneCanEscBus>(*can_, bc);
    if (bus_->config_error() != nullptr) {
      err = std::string("[esc] ") + bus_->config_error();
      return false;
    }
    if (!bus_->start()) {
      err = "ESC bus " + fc.esc.interface + ": cannot open (interface missing or down; errno " +
            std::to_string(can_->last_errno()) + ")";
      return false;
    }
    esc_ = std::make_unique<InlineEscBus>(*bus_);
    return true;
  }

  [[nodiscard]] const char* name() const override { return "linux"; }
  [[nodiscard]] const char* vehicle() const override { return "quadrotor"; }
  [[nodiscard]] FlightMission mission() const override { return mission_; }
  hal::LidarSource& lidar() override { return *receiver_; }
  hal::OdometrySource& odometry(std::size_t reader) override { return fanout_.at(reader); }
  hal::ImuSource* imu() override { return receiver_.get(); }
  hal::EscBus* esc() override { return esc_.get(); }
  [[nodiscard]] std::uint64_t odometry_integrity_faults() const override {
    return integrity_.load(std::memory_order_acquire);
  }

  void start() override {
    if (running_.exchange(true)) return;
    receiver_->start();
    odom_thread_ = std::thread([this] {
      hal::OdometrySample s;
      while (running_.load(std::memory_order_relaxed)) {
        while (odom_->poll(s)) {
          for (auto& ch : fanout_) ch.publish(s);
        }
        if (odom_->fault() != hal::odometry_udp::OdometryFault::kNone) faults_.fetch_add(1, std::memory_order_relaxed);
        integrity_.store(odom_->stream().integrity_faults(), std::memory_order_release);
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    });
  }
  void stop() override {
    if (!running_.exchange(false)) return;
    if (odom_thread_.joinable()) odom_thread_.join();
    receiver_->stop();
  }
  void report(nlohmann::json& rep) const override {
    rep["lidar"] = lidar_report(*receiver_);
    if (opt_.setup_lidar) {
      rep["lidar"]["discovery"] = {{"sn", discovered_.sn}, {"requests", discovered_.requests},
                                   {"waited_ms", discovered_.waited_ms}};
    }
    const hal::EscBusStats es = bus_->stats();
    rep["esc"] = {{"accepted", es.accepted},
                  {"sent", es.sent},
                  {"confirmed", es.confirmed},
                  {"dropped_stale", es.dropped_stale},
                  {"rejected_bus_down", es.rejected_bus_down},
                  {"status_received", es.status_received},
                  {"bus_off_events", es.bus_off_events}};
    {
      const lx::UdpOdometryCounters& c = odom_->counters();
      using hal::odometry_udp::AuthVerdict;
      rep["odometry_input"] = {{"authenticated", odom_->authenticated()},
                               {"datagrams", c.datagrams},
                               {"foreign_source", c.foreign_source},
                               {"wrong_port", c.wrong_port},
                               {"signed_unchecked", c.signed_unchecked},
                               {"verified", c.auth_count(AuthVerdict::kOk)},
                               {"unsigned", c.auth_count(AuthVerdict::kUnsigned)},
                               {"bad_mac", c.auth_count(AuthVerdict::kBadMac)},
                               {"replay", c.auth_count(AuthVerdict::kReplay)},
                               {"truncated", c.auth_count(AuthVerdict::kTruncated)},
                               {"malformed", c.auth_count(AuthVerdict::kMalformed)}};
    }
    rep["odometry_fault_polls"] = faults_.load();
    rep["odometry_integrity_faults"] = integrity_.load();
    rep["goal"] = {mission_.goal.x(), mission_.goal.y(), mission_.goal.z()};
  }

 private:
  const hal::Clock& clock_;
  LinuxBackendOptions opt_;
  FlightMission mission_;
  lx::DiscoveredSensor discovered_;
  std::unique_ptr<lx::LivoxReceiver> receiver_;
  std::unique_ptr<lx::UdpOdometrySource> odom_;
  std::array<OdometryFanout, kOdometryReaders> fanout_;
  std::unique_ptr<hal::SocketCanTransport> can_;
  std::unique_ptr<hal::DroneCanEscBus> bus_;
  std::unique_ptr<InlineEscBus> esc_;
  std::thread odom_thread_;
  std::atomic<bool> running_{false};
  std::atomic<std::uint64_t> faults_{0};
  std::atomic<std::uint64_t> integrity_{0};  ///< NaN + bad value + jump faults (the failsafe's)
};

}  // namespace

std::unique_ptr<FlightBackend> make_linux_backend(const LinuxBackendOptions& opt, const FlightConfig& fc,
                                                  const hal::Clock& clock, std::string& err) {
  auto b = std::make_unique<LinuxBackend>(clock, opt);
  if (!b->init(fc, err)) return nullptr;
  return b;
}

}  // namespace irbl::app
