#include "sitl_world.hpp"

#include "irbl/config/rate_groups.hpp"

#include <algorithm>
#include <chrono>
#include <pthread.h>
#include <sched.h>
#include <cmath>
#include <span>

namespace irbl::app {
namespace {
// The IMU and ESC hardware at the attitude rate, one LiDAR frame per map cycle.
constexpr std::int64_t kPhysicsPeriodNs = rates::group(rates::GroupId::kAttitude).period_ns;
constexpr std::int64_t kLidarPeriodNs = rates::group(rates::GroupId::kMap).period_ns;
constexpr double kGyroNoise = 0.003;                  // rad/s per sample (MEMS class, as the simulator's IMU)
constexpr double kAccelNoise = 0.05;                  // m/s^2 per sample
constexpr double kMaxRpm = 9000.0;                    // the ESCs' rpm at full command (telemetry scale)

void sleep_until_ns(const hal::Clock& clock, std::int64_t t) {
  const std::int64_t now = clock.now_ns();
  if (t > now) std::this_thread::sleep_for(std::chrono::nanoseconds(t - now));
}
}  // namespace

bool SitlWorld::OdometryChannel::poll(hal::OdometrySample& out) {
  if (!buf_.update()) return false;
  out = buf_.read();
  return true;
}

SitlWorld::SitlWorld(const models::World& world, const hal::Clock& clock, const models::VehicleState& start,
                     const models::LidarConfig& lidar, SitlVehicle vehicle, std::uint64_t seed)
    : kind_(vehicle),
      truth_(start),
      imu_rng_(seed ^ 0x1a2b3c4dULL),
      world_(world),
      clock_(clock),
      vehicle_(std::make_unique<models::ReferenceVehicle>(start)),
      lidar_(std::make_unique<models::LidarSim>(lidar)),
      scan_(std::make_unique<models::LidarScan>()),
      lidar_link_(seed),
      odom_link_(seed) {
  (void)quad_.configure(control::QuadrotorParams{});
  control::QuadrotorState x;
  x.p = start.p;
  x.v = start.v;
  x.q = start.q;
  x.rotor.fill(quad_.hover_command());  // airborne in hover at the start position
  quad_.reset(x);
  motor_cmd_.fill(quad_.hover_command());
  if (kind_ == SitlVehicle::kQuadrotor) {
    const std::size_t n = quad_.params().geometry.count;
    models::EscMotorParams mp;  // the quadrotor's rotors: their time constant, a 6S pack
    mp.max_rpm = kMaxRpm;
    mp.tau_s = quad_.params().motor_time_constant;
    mp.battery_v = 22.2;
    can_ = std::make_unique<SitlCanTransport>(clock_, seed);
    escs_ = std::make_unique<SitlEscNodes>(*can_, n, quad_.hover_command(), mp);
    hal::DroneCanEscBusConfig bc;
    bc.motor_count = static_cast<std::uint8_t>(n);
    esc_bus_ = std::make_unique<hal::DroneCanEscBus>(*can_, bc);
    (void)esc_bus_->start();  // the in-process transport is always there
    esc_view_ = std::make_unique<InlineEscBus>(*esc_bus_);
  }
  lidar_pose_.write_slot() = start;
  lidar_pose_.publish();
}

SitlWorld::~SitlWorld() { stop(); }

void SitlWorld::start() {
  if (running_.exchange(true)) return;
  physics_ = std::thread([this] { physics_main(); });
  // The physics thread stands in for the IMU and ESC hardware: it must not be starved by a loaded
  // machine (a 50 ms stall reads as a silent IMU), nor preempt the flight code it simulates (at
  // priority 95 it added 2 ms spikes to the attitude group's run time). SCHED_FIFO at the lowest
  // RT priority when permitted: above every normal thread, below every rate group.
  sched_param sp{};
  sp.sched_priority = sched_get_priority_min(SCHED_FIFO);
  physics_rt_ = pthread_setschedparam(physics_.native_handle(), SCHED_FIFO, &sp) == 0;
  lidar_thread_ = std::thread([this] { lidar_main(); });
}

void SitlWorld::stop() {
  running_.store(false);
  if (physics_.joinable()) physics_.join();
  if (lidar_thread_.joinable()) lidar_thread_.join();
}

void SitlWorld::command(const pipeline::PositionReference& ref) {
  cmd_.write_slot() = ref;
  cmd_.publish();
}

bool SitlWorld::add_tasks(hal::Scheduler& sched) {
  const int g = sched.add_group({"world", kPhysicsPeriodNs, 0, 0, -1});
  return g >= 0 && sched.add_task(g, physics_task_, "physics", 1, 0) &&
         sched.add_task(g, lidar_task_, "lidar", static_cast<std::uint32_t>(kLidarPeriodNs / kPhysicsPeriodNs), 0);
}

void SitlWorld::physics_main() {
  std::int64_t next = clock_.now_ns();
  while (running_.load()) {
    next += kPhysicsPeriodNs;
    sleep_until_ns(clock_, next);
    physics_tick();
  }
}

void SitlWorld::lidar_main() {
  // Frames on the assembler's windows (multiples of the frame period in sensor time, which here is
  // the clock's): a frame rendered across a window boundary would be published in two halves.
  std::int64_t next = clock_.now_ns() / kLidarPeriodNs * kLidarPeriodNs;
  while (running_.load()) {
    next += kLidarPeriodNs;
    sleep_until_ns(clock_, next);
    lidar_tick();
  }
}

void SitlWorld::physics_tick() {
  const std::int64_t now = clock_.now_ns();
  if (prev_tick_ns_ > 0 && 1e-6 * static_cast<double>(now - prev_tick_ns_) > stats_.max_physics_gap_ms) {
    stats_.max_physics_gap_ms = 1e-6 * static_cast<double>(now - prev_tick_ns_);
    stats_.max_physics_gap_at_ns = now;
  }
  prev_tick_ns_ = now;
  if (kind_ == SitlVehicle::kQuadrotor) {
    step_quadrotor(1e-9 * kPhysicsPeriodNs, now);
  } else {
    cmd_.update();
    vehicle_->step(1e-9 * kPhysicsPeriodNs, cmd_.read());
    truth_ = vehicle_->state();
  }
  const models::VehicleState& s = truth_;
  update_stats(s);
  hal::OdometrySample measured;
  measured.stamp_ns = now;
  measured.position = s.p;
  measured.velocity = s.v;
  measured.attitude = s.q;
  hal::OdometrySample received;
  if (odom_enabled_.load() && odom_link_.send(measured, now, received)) {
    for (OdometryChannel& ch : odom_) {
      ch.buf_.write_slot() = received;
      ch.buf_.publish();
      ch.last_ns_.store(now);
    }
  }
  lidar_pose_.write_slot() = s;
  lidar_pose_.publish();
}

void SitlWorld::update_stats(const models::VehicleState& s) {
  if (have_prev_) stats_.path_length += (s.p - prev_p_).norm();
  prev_p_ = s.p;
  have_prev_ = true;
  stats_.min_obstacle_distance = std::min(stats_.min_obstacle_distance, world_.distance(s.p, 3.0));
  stats_.min_height = std::min(stats_.min_height, s.p.z() - (world_.ground_enabled() ? world_.ground_z() : 0.0));
  const double cos_tilt = std::clamp((s.q * Vec3::UnitZ()).z(), -1.0, 1.0);
  stats_.max_tilt_deg = std::max(stats_.max_tilt_deg, std::acos(cos_tilt) * 180.0 / 3.14159265358979323846);
}

void SitlWorld::step_quadrotor(double dt, std::int64_t now) {
  // The ESC nodes take the RawCommands on the bus (the newest wins) and answer them with Status.
  const std::size_t n = quad_.params().geometry.count;
  escs_->tick(dt, std::span<double>(motor_cmd_.data(), n));
  const Vec3 v_before = quad_.state().v;
  (void)quad_.step(dt, std::span<const double>(motor_cmd_.data(), n));
  // Ground contact (the model has none): a vehicle at or below the ground rests on it, and its
  // IMU reads the ground's reaction (1 g up, no rotation), as a real one on the ground does.
  bool on_ground = false;
  if (world_.ground_enabled() && quad_.state().p.z() < world_.ground_z()) {
    control::QuadrotorState g = quad_.state();
    g.p.z() = world_.ground_z();
    g.v = Vec3::Zero();
    g.w = Vec3::Zero();
    quad_.reset(g);
    on_ground = true;
  }
  const control::QuadrotorState& x = quad_.state();
  truth_.p = x.p;
  truth_.v = x.v;
  truth_.a = (x.v - v_before) / dt;
  truth_.q = x.q;
  control::ImuSample m = quad_.imu();
  if (on_ground) {
    m.accel = x.q.conjugate() * Vec3(0.0, 0.0, quad_.params().gravity);
    m.gyro = Vec3::Zero();
  }
  hal::ImuSample s;
  s.stamp_ns = now;
  s.gyro = m.gyro + Vec3(imu_rng_.normal(), imu_rng_.normal(), imu_rng_.normal()) * kGyroNoise;
  s.accel = m.accel + Vec3(imu_rng_.normal(), imu_rng_.normal(), imu_rng_.normal()) * kAccelNoise;
  if (imu_enabled_.load()) {
    if (imu_.q_.try_push(s) != ContainerStatus::kOk) imu_.overflows_.fetch_add(1);
    imu_.last_ns_.store(now);
  }
}

void SitlWorld::lidar_tick() {
  if (!lidar_enabled_.load()) return;
  lidar_pose_.update();
  const models::VehicleState s = lidar_pose_.read();
  const std::int64_t now = clock_.now_ns();
  (void)lidar_->scan(world_, s.p, s.q, {}, now, scan_.get());
  const std::uint64_t before = lidar_link_.assembler().counters().frames_published;
  lidar_link_.send(*scan_);
  if (lidar_link_.assembler().counters().frames_published != before) last_frame_ns_.store(now);
}

const hal::LidarFrame* SitlWorld::acquire_frame() { return lidar_link_.assembler().acquire_frame(); }

void SitlWorld::release_frame(const hal::LidarFrame* frame) { lidar_link_.assembler().release_frame(frame); }

}  // namespace irbl::app
