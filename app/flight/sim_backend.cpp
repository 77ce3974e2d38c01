#include "sim_backend.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numbers>

#include "irbl/models/world_generators.hpp"
#include "sitl_world.hpp"

namespace irbl::app {
namespace {

class SimBackend final : public FlightBackend {
 public:
  SimBackend(models::World world, const hal::Clock& clock, const SimBackendOptions& opt) : world_(std::move(world)) {
    const auto& task = world_.tasks().at(0);
    mission_.start = task.start;
    mission_.goal = task.goal;
    // A 100 m x 100 m global map centred between start and goal, 1 m below the ground.
    mission_.global_map_origin =
        Vec3(0.5 * (task.start.x() + task.goal.x()) - 50.0, 0.5 * (task.start.y() + task.goal.y()) - 50.0, -1.0);
    mission_.external_neighbours = true;  // SITL flies one robot: nobody else to see
    models::VehicleState s0;
    s0.p = task.start;
    const Vec3 d = task.goal - task.start;
    s0.q = Eigen::Quaterniond(Eigen::AngleAxisd(std::atan2(d.y(), d.x()), Vec3::UnitZ()));
    models::LidarConfig lc;
    lc.seed = opt.seed;
    lc.mount_pitch_rad = -opt.lidar_pitch_deg * std::numbers::pi / 180.0;  // the sim's pitch is nose-down
    lc.mount_roll_rad = opt.lidar_roll_deg * std::numbers::pi / 180.0;
    lc.v_min_deg = opt.lidar_window_min_deg;
    lc.v_max_deg = opt.lidar_window_max_deg;
    lc.mount_offset = opt.lidar_offset;
    sitl_ = std::make_unique<SitlWorld>(world_, clock, s0, lc,
                                        opt.quadrotor ? SitlVehicle::kQuadrotor : SitlVehicle::kReference, opt.seed);
  }

  [[nodiscard]] const char* name() const override { return "sim"; }
  [[nodiscard]] const char* vehicle() const override {
    return sitl_->vehicle() == SitlVehicle::kQuadrotor ? "quadrotor" : "reference";
  }
  [[nodiscard]] FlightMission mission() const override { return mission_; }
  hal::LidarSource& lidar() override { return *sitl_; }
  hal::OdometrySource& odometry(std::size_t reader) override { return sitl_->odometry(reader); }
  hal::ImuSource* imu() override { return quadrotor() ? &sitl_->imu() : nullptr; }
  hal::EscBus* esc() override { return quadrotor() ? &sitl_->esc() : nullptr; }
  void command_reference(const pipeline::PositionReference& ref) override { sitl_->command(ref); }
  void start() override {
    if (!lockstep_) sitl_->start();
  }
  void stop() override { sitl_->stop(); }
  bool add_lockstep_tasks(hal::Scheduler& sched) override {
    lockstep_ = sitl_->add_tasks(sched);
    return lockstep_;
  }
  bool set_fault(const FaultSpec& f, bool active) override {
    switch (f.kind) {
      case FaultKind::kLidarSilent:
        sitl_->set_lidar(!active);
        return true;
      case FaultKind::kLidarLoss:
        sitl_->lidar_link().set_loss(active ? f.rate : 0.0);
        return true;
      case FaultKind::kLidarBurst:
        sitl_->lidar_link().set_burst(active ? f.rate : 0.0);
        return true;
      case FaultKind::kLidarReorder:
        sitl_->lidar_link().set_reorder(active ? f.rate : 0.0);
        return true;
      case FaultKind::kLidarDuplicate:
        sitl_->lidar_link().set_duplicate(active ? f.rate : 0.0);
        return true;
      case FaultKind::kLidarCorrupt:
        sitl_->lidar_link().set_corrupt(active ? f.rate : 0.0);
        return true;
      case FaultKind::kOdometryNan:
        sitl_->odometry_link().set_nan(active);
        return true;
      case FaultKind::kOdometryJump:
        sitl_->odometry_link().set_jump(active ? f.rate : 0.0);
        return true;
      case FaultKind::kOdometryStale:
        sitl_->odometry_link().set_stale(active ? f.rate : 0.0);
        return true;
      case FaultKind::kOdometryRate:
        sitl_->odometry_link().set_rate(active ? f.rate : 0.0);
        return true;
      case FaultKind::kOdometryCorrupt:
        sitl_->odometry_link().set_corrupt(active ? f.rate : 0.0);
        return true;
      case FaultKind::kOdometryDuplicate:
        sitl_->odometry_link().set_duplicate(active ? f.rate : 0.0);
        return true;
      case FaultKind::kImuSilent:
        if (!quadrotor()) return false;
        sitl_->set_imu(!active);
        return true;
      case FaultKind::kOdometrySilent:
        sitl_->set_odometry(!active);
        return true;
      case FaultKind::kEscSilent:
        if (!quadrotor()) return false;
        // Telemetry lost; the motors still follow their commands (a dead bus is not this fault).
        for (std::size_t m = 0; m < cap::kMaxMotors; ++m) {
          if (f.motor < 0 || static_cast<std::size_t>(f.motor) == m) sitl_->set_esc_motor_reporting(m, !active);
        }
        return true;
      case FaultKind::kCanBusOff:
        if (!quadrotor()) return false;  // the reference vehicle has no ESC bus
        sitl_->set_can_bus_off(active);
        return true;
      case FaultKind::kCanEnobufs:
        if (!quadrotor()) return false;
        sitl_->set_can_enobufs(active ? f.rate : 0.0);
        return true;
      case FaultKind::kClockStep:  // one time source for both sensors, as PTP on the robot
        sitl_->lidar_link().set_clock_step(active ? f.rate : 0.0);
        sitl_->odometry_link().set_clock_step(active ? f.rate : 0.0);
        return true;
      case FaultKind::kOverrun:
      case FaultKind::kCpuHog:
        return false;  // the executive's or the host's, not the world's
    }
    return false;
  }
  [[nodiscard]] std::uint64_t odometry_integrity_faults() const override {
    return sitl_->odometry_link().integrity_faults();
  }
  void report(nlohmann::json& rep) const override {
    const auto& truth = sitl_->truth();
    rep["final_position"] = {truth.p.x(), truth.p.y(), truth.p.z()};
    rep["goal"] = {mission_.goal.x(), mission_.goal.y(), mission_.goal.z()};
    rep["lidar_frames_dropped"] = sitl_->frames_dropped();
    links_report(rep);
    rep["esc_stale_dropped"] = sitl_->esc_stale_dropped();
    esc_report(rep);
    const SitlFlightStats& st = sitl_->flight_stats();
    const double cos_tilt = std::clamp((truth.q * Vec3::UnitZ()).z(), -1.0, 1.0);
    rep["flight"] = {{"start", {mission_.start.x(), mission_.start.y(), mission_.start.z()}},
                     {"tilt_deg", std::acos(cos_tilt) * 180.0 / std::numbers::pi},  // now (the end, after a run)
                     {"min_obstacle_distance_m", st.min_obstacle_distance},
                     {"min_height_m", st.min_height},
                     {"max_tilt_deg", st.max_tilt_deg},
                     {"path_length_m", st.path_length},
                     {"max_physics_gap_ms", st.max_physics_gap_ms},
                     {"max_physics_gap_at_ns", st.max_physics_gap_at_ns}};
    rep["imu_overflows"] = sitl_->imu_overflows();
    rep["sitl_physics_fifo"] = sitl_->physics_realtime();
  }

 private:
  /// The wire path's counters: what the faults did and what the decoders and checks made of it.
  void links_report(nlohmann::json& rep) const {
    const SitlLidarLink& l = sitl_->lidar_link();
    const auto& d = l.decoder();
    const auto& a = l.assembler_counters();
    rep["lidar_link"] = {{"sent", l.faults().sent},         {"lost", l.faults().lost},
                         {"duplicated", l.faults().duplicated}, {"reordered", l.faults().reordered},
                         {"corrupted", l.faults().corrupted}, {"accepted", d.accepted},
                         {"bad_crc", d.bad_crc},               {"out_of_order", d.out_of_order},
                         {"gaps", d.gaps},                     {"lost_packets", d.lost_packets},
                         {"frames_published", a.frames_published}, {"points_late", a.points_late},
                         {"time_resets", a.time_resets}, {"time_steps", a.time_steps},
                         {"last_time_step_ns", a.last_time_step_ns}, {"packets_time_suspect", a.packets_time_suspect}};
    const SitlOdometryLink& o = sitl_->odometry_link();
    using hal::odometry_udp::OdometryFault;
    nlohmann::json rejected;
    for (auto k : {OdometryFault::kMalformed, OdometryFault::kNotFinite, OdometryFault::kBadValue,
                   OdometryFault::kReordered, OdometryFault::kStale, OdometryFault::kJump, OdometryFault::kTimeStep}) {
      rejected[hal::odometry_udp::to_string(k)] = o.stream().count(k);
    }
    rep["odometry_link"] = {{"sent", o.faults().sent},
                            {"corrupted", o.faults().corrupted},
                            {"duplicated", o.faults().duplicated},
                            {"accepted", o.stream().accepted()},
                            {"rejected", rejected},
                            {"time_offset_ns", o.stream().time_offset_ns()},
                            {"last_time_step_ns", o.stream().last_time_step_ns()},
                            {"integrity_faults", o.integrity_faults()}};
  }

  /// The CAN path of the quadrotor: the bus's accounting, the transport's faults, the ESC nodes.
  void esc_report(nlohmann::json& rep) const {
    const hal::DroneCanEscBus* bus = sitl_->esc_bus();
    if (bus == nullptr) return;
    const hal::EscBusStats s = bus->stats();
    const hal::EscFaults f = bus->faults(bus_now_ns());
    rep["esc_bus"] = {{"accepted", s.accepted},
                      {"sent", s.sent},
                      {"confirmed", s.confirmed},
                      {"dropped_stale", s.dropped_stale},
                      {"dropped_superseded", s.dropped_superseded},
                      {"dropped_partial", s.dropped_partial},
                      {"dropped_bus_down", s.dropped_bus_down},
                      {"dropped_queue_full", s.dropped_queue_full},
                      {"failed_write", s.failed_write},
                      {"in_queue", s.in_queue},
                      {"rejected_bus_down", s.rejected_bus_down},
                      {"rejected_queue_full", s.rejected_queue_full},
                      {"write_retries", s.write_retries},
                      {"confirm_timeouts", s.confirm_timeouts},
                      {"status_received", s.status_received},
                      {"rx_rejected", s.rx_rejected},
                      {"bus_off_events", s.bus_off_events},
                      {"bus_off", f.bus_off},
                      {"down_events", s.down_events}};
    const SitlCanCounters c = sitl_->can()->counters();
    rep["can"] = {{"frames_out", c.frames_out},         {"frames_in", c.frames_in},
                  {"enobufs", c.enobufs},               {"writes_bus_off", c.writes_bus_off},
                  {"missed_bus_off", c.missed_bus_off}, {"queue_full", c.queue_full},
                  {"bus_off_events", c.bus_off_events}, {"restarts", c.restarts}};
    const SitlEscCounters e = sitl_->esc_nodes()->counters();
    rep["esc_nodes"] = {{"commands", e.commands}, {"rx_rejected", e.rx_rejected}, {"status_sent", e.status_sent}};
  }
  [[nodiscard]] std::int64_t bus_now_ns() const { return sitl_->can()->now_ns(); }

  [[nodiscard]] bool quadrotor() const { return sitl_->vehicle() == SitlVehicle::kQuadrotor; }

  models::World world_;  // SitlWorld keeps a reference: declared first, destroyed last
  FlightMission mission_;
  std::unique_ptr<SitlWorld> sitl_;
  bool lockstep_ = false;
};

}  // namespace

std::unique_ptr<FlightBackend> make_sim_backend(const SimBackendOptions& opt, const hal::Clock& clock,
                                                std::string& err) {
  models::World world;
  if (!opt.world_file.empty()) {
    if (!world.load(opt.world_file, &err)) return nullptr;
  } else {
    models::GeneratorParams gp;
    if (!models::parse_scenario(opt.scenario, &gp.scenario)) {
      err = "unknown scenario '" + opt.scenario + "'";
      return nullptr;
    }
    gp.robots = 1;
    gp.seed = opt.seed;
    gp.delta = opt.delta;
    models::GeneratorInfo info;
    world = models::generate_world(gp, &info);
    if (!info.ok) {
      err = "world: " + info.message;
      return nullptr;
    }
  }
  if (world.tasks().empty()) {
    err = "world has no robot task";
    return nullptr;
  }
  return std::make_unique<SimBackend>(std::move(world), clock, opt);
}

}  // namespace irbl::app
