// The failsafe chain of irbl-flight (flight_tasks.hpp's AttitudeTask + FailsafeMonitor) on the
// lockstep executive: SITL flights with one injected fault each, deterministic, so the exact mode
// sequence and its times are asserted against the monitor's thresholds (the oracle: the fault's
// time, the sensor's last sample before it, the threshold, rounded up to the next attitude tick),
// and the vehicle's hover and descent against its true state.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fault_injector.hpp"
#include "fault_spec.hpp"
#include "flight_config.hpp"
#include "flight_stack.hpp"
#include "irbl/config/rate_groups.hpp"
#include "irbl/hal/livox/frame_assembler.hpp"
#include "irbl/hal/odometry_udp/odometry_stream_check.hpp"
#include "irbl/hal/sensor_clock.hpp"
#include "irbl/hal/sim/lockstep_executive.hpp"
#include "irbl/hal/sim/sim_clock.hpp"
#include "lockstep_flight.hpp"
#include "sim_backend.hpp"

namespace irbl::app {
namespace {

using pipeline::FailsafeReason;
using pipeline::VehicleMode;

constexpr std::int64_t kTick = rates::group(rates::GroupId::kAttitude).period_ns;
constexpr std::int64_t kFrame = rates::group(rates::GroupId::kMap).period_ns;

struct Sample {
  double t_s;
  Vec3 p;
  double tilt_deg;  ///< angle between body z and world z
};

/// One SITL flight (scenario "single", quadrotor) on the lockstep clock with the given faults.
class LockstepFlight {
 public:
  explicit LockstepFlight(const std::vector<std::string>& specs, bool quadrotor = true) {
    (void)clock_.advance(1'000'000'000);
    std::vector<FaultSpec> faults;
    for (const std::string& s : specs) {
      FaultSpec f;
      EXPECT_EQ(parse_fault_spec(s, f), "");
      faults.push_back(f);
    }
    SimBackendOptions so;
    so.scenario = "single";
    so.quadrotor = quadrotor;
    so.delta = fc_.cell_params.delta;
    std::string err;
    backend_ = make_sim_backend(so, clock_, err);
    EXPECT_TRUE(backend_) << err;
    EXPECT_EQ(stack_.init(*backend_, fc_), "");
    start_ns_ = clock_.now_ns();
    injector_ = std::make_unique<FaultInjector>(*backend_, faults, start_ns_);
    EXPECT_EQ(wire_lockstep(exec_, *backend_, stack_, *injector_), "");
    backend_->start();
  }

  /// Runs to `t_s` after the start, sampling the true position every 50 ms.
  void run_to(double t_s) {
    const std::int64_t until = start_ns_ + static_cast<std::int64_t>(std::llround(t_s * 1e9));
    while (clock_.now_ns() < until) {
      exec_.run_until(std::min(until, clock_.now_ns() + 50'000'000));
      nlohmann::json rep;
      backend_->report(rep);
      const auto& p = rep["final_position"];
      track_.push_back({rel(clock_.now_ns()), Vec3(p[0].get<double>(), p[1].get<double>(), p[2].get<double>()),
                        rep["flight"]["tilt_deg"].get<double>()});
      max_tilt_deg_ = rep["flight"]["max_tilt_deg"].get<double>();
    }
  }

  [[nodiscard]] double rel(std::int64_t ns) const { return 1e-9 * static_cast<double>(ns - start_ns_); }
  [[nodiscard]] std::vector<pipeline::FailsafeEvent> events() const {
    std::vector<pipeline::FailsafeEvent> out;
    const auto& ev = stack_.failsafe().events();
    for (std::size_t i = 0; i < ev.size(); ++i) out.push_back(*ev.at(i));
    return out;
  }
  /// The true position at the last sample at or before t_s.
  [[nodiscard]] Vec3 at(double t_s) const {
    Vec3 p = track_.front().p;
    for (const Sample& s : track_) {
      if (s.t_s <= t_s + 1e-9) p = s.p;
    }
    return p;
  }
  [[nodiscard]] const std::vector<Sample>& track() const { return track_; }
  /// The backend's report now (truth, link and bus counters).
  [[nodiscard]] nlohmann::json report() const {
    nlohmann::json rep;
    backend_->report(rep);
    return rep;
  }
  /// Largest tilt over the samples in [from_s, to_s].
  [[nodiscard]] double max_tilt_deg(double from_s, double to_s) const {
    double m = 0.0;
    for (const Sample& s : track_) {
      if (s.t_s >= from_s - 1e-9 && s.t_s <= to_s + 1e-9) m = std::max(m, s.tilt_deg);
    }
    return m;
  }
  [[nodiscard]] double max_tilt_deg() const { return max_tilt_deg_; }
  [[nodiscard]] const FlightConfig& config() const { return fc_; }
  FlightStack& stack() { return stack_; }

 private:
  FlightConfig fc_;
  hal::sim::SimClock clock_;
  hal::sim::LockstepExecutive exec_{clock_};
  std::unique_ptr<FlightBackend> backend_;
  FlightStack stack_;
  std::unique_ptr<FaultInjector> injector_;
  std::int64_t start_ns_ = 0;
  std::vector<Sample> track_;
  double max_tilt_deg_ = 0.0;
};

/// The first attitude tick strictly after `t_s` (the monitor fires when a silence exceeds its limit).
double first_tick_after(double t_s) {
  const double tick = 1e-9 * static_cast<double>(kTick);
  return (std::floor(t_s / tick + 1e-9) + 1.0) * tick;
}

struct Expected {
  VehicleMode mode;
  FailsafeReason reason;
  double t_s;
};

void expect_events(const LockstepFlight& f, const std::vector<Expected>& want) {
  const auto got = f.events();
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(got[i].mode, want[i].mode) << i;
    EXPECT_EQ(got[i].reason, want[i].reason) << i;
    EXPECT_NEAR(f.rel(got[i].stamp_ns), want[i].t_s, 1e-6) << i;
  }
}

/// Hover holds the vehicle, the descent runs at the landing speed, it ends on the ground, level.
void expect_hover_then_descent(const LockstepFlight& f, double hover_s, double land_s, double drift_m) {
  const pipeline::PipelineConfig pc = pipeline_config(f.config(), Vec3::Zero());
  if (hover_s < land_s) {
    EXPECT_LT((f.at(land_s) - f.at(hover_s)).head<2>().norm(), drift_m) << "hover held";
    EXPECT_NEAR(f.at(land_s).z(), f.at(hover_s).z(), 0.25) << "hover held its height";
  }
  const double z0 = f.at(land_s).z();
  // The target descends at the landing speed from the land event; the MPC's reference reaches
  // that rate within about 1.5 s (its jerk and acceleration limits), so the third second falls at it.
  const double fall = f.at(land_s + 2.0).z() - f.at(land_s + 3.0).z();
  EXPECT_NEAR(fall, pc.landing_speed * 1.0, 0.12) << "descent rate";
  EXPECT_LT(f.at(land_s + 3.0).z(), z0 - 0.8);
  EXPECT_LT((f.at(land_s + 3.0) - f.at(land_s)).head<2>().norm(), drift_m) << "descends in place";
  EXPECT_LT(f.track().back().p.z(), pc.ground_z + 0.15) << "on the ground";
  EXPECT_LT(f.max_tilt_deg(), 45.0) << "never out of control (a hard brake into the hover tilts ~40 deg)";
}

// Nominal: no fault, no failsafe event, the mission progresses (the single-robot world is Table
// I's dense forest: a few metres in 12 s).
TEST(FailsafeLockstep, NominalFlightHasNoEvent) {
  LockstepFlight f({});
  f.run_to(12.0);
  EXPECT_TRUE(f.events().empty());
  EXPECT_EQ(f.stack().state().mode.load(), VehicleMode::kNominal);
  EXPECT_GT(f.at(12.0).x() - f.at(0.0).x(), 2.5) << "flies toward the goal";
  EXPECT_GT(f.track().back().p.z(), 0.5) << "airborne";
}

// LiDAR silent from 3 s: its last frame was at 2.9 s; hover when the silence exceeds the limit,
// land after hover_before_land, landed after land_duration.
TEST(FailsafeLockstep, LidarSilenceHoversThenLands) {
  LockstepFlight f({"lidar-silent@3"});
  f.run_to(19.0);
  const auto& fs = f.config().failsafe;
  const double hover = first_tick_after(3.0 - 1e-9 * kFrame + 1e-9 * fs.lidar_silence_ns);
  const double land = hover + 1e-9 * fs.hover_before_land_ns;
  expect_events(f, {{VehicleMode::kHover, FailsafeReason::kLidarSilent, hover},
                    {VehicleMode::kLand, FailsafeReason::kNone, land},
                    {VehicleMode::kLanded, FailsafeReason::kNone, land + 1e-9 * fs.land_duration_ns}});
  expect_hover_then_descent(f, hover, land, 1.0);
}

// IMU silent from 3 s (last sample one tick before): no attitude without it, so land at once; the
// attitude follows the odometry's and the vehicle comes down level.
TEST(FailsafeLockstep, ImuSilenceLandsOnTheOdometryAttitude) {
  LockstepFlight f({"imu-silent@3"});
  f.run_to(16.0);
  const auto& fs = f.config().failsafe;
  const double land = first_tick_after(3.0 - 1e-9 * kTick + 1e-9 * fs.imu_silence_ns);
  expect_events(f, {{VehicleMode::kLand, FailsafeReason::kImuSilent, land},
                    {VehicleMode::kLanded, FailsafeReason::kNone, land + 1e-9 * fs.land_duration_ns}});
  expect_hover_then_descent(f, land, land, 1.0);
}

// Odometry silent from 3 s: hover, then land, on the IMU's dead reckoning with the drag-observed
// velocity; it drifts, but by metres, not tens of metres.
TEST(FailsafeLockstep, OdometrySilenceHoversAndLandsOnDeadReckoning) {
  LockstepFlight f({"odometry-silent@3"});
  f.run_to(19.0);
  const auto& fs = f.config().failsafe;
  const double hover = first_tick_after(3.0 - 1e-9 * kTick + 1e-9 * fs.odometry_silence_ns);
  const double land = hover + 1e-9 * fs.hover_before_land_ns;
  expect_events(f, {{VehicleMode::kHover, FailsafeReason::kOdometrySilent, hover},
                    {VehicleMode::kLand, FailsafeReason::kNone, land},
                    {VehicleMode::kLanded, FailsafeReason::kNone, land + 1e-9 * fs.land_duration_ns}});
  expect_hover_then_descent(f, hover, land, 2.0);
  // Gyro-only attitude with the bias learned in flight (~0.002 rad/s off): metres of drift over the
  // 16 s without odometry, where the frozen odometry flew the vehicle 28 m off and flipped it.
  EXPECT_LT((f.track().back().p - f.at(3.0)).head<2>().norm(), 5.0) << "drift over the whole landing";
}

// NaN positions for 10 ms from 3 s (a diverged estimator): the stream check's first integrity
// fault hovers the vehicle in the same tick.
TEST(FailsafeLockstep, OdometryNanHoversAtOnce) {
  LockstepFlight f({"odometry-nan@3+0.01"});
  f.run_to(13.0);
  const auto& fs = f.config().failsafe;
  const double land = 3.0 + 1e-9 * fs.hover_before_land_ns;
  expect_events(f, {{VehicleMode::kHover, FailsafeReason::kSensorFault, 3.0},
                    {VehicleMode::kLand, FailsafeReason::kNone, land}});
  EXPECT_EQ(f.events()[0].source, static_cast<std::uint8_t>(pipeline::Sensor::kOdometry));
  f.run_to(19.0);
  expect_hover_then_descent(f, 3.0, land, 1.0);
}

// The estimate jumps 2 m at 3 s (and stays off): the jump check fires at once; every later message
// jumps against the last accepted one, so the odometry is also lost, and the landing is dead-reckoned.
TEST(FailsafeLockstep, OdometryJumpHoversAtOnceAndLandsOnDeadReckoning) {
  LockstepFlight f({"odometry-jump@3/2"});
  f.run_to(19.0);
  const auto& fs = f.config().failsafe;
  const double land = 3.0 + 1e-9 * fs.hover_before_land_ns;
  expect_events(f, {{VehicleMode::kHover, FailsafeReason::kSensorFault, 3.0},
                    {VehicleMode::kLand, FailsafeReason::kNone, land},
                    {VehicleMode::kLanded, FailsafeReason::kNone, land + 1e-9 * fs.land_duration_ns}});
  expect_hover_then_descent(f, 3.0, land, 2.0);
  EXPECT_LT((f.track().back().p - f.at(3.0)).head<2>().norm(), 5.0) << "drift over the whole landing";
}

// ESC telemetry lost from 3 s (the motors still follow commands): land, controlled.
TEST(FailsafeLockstep, EscTelemetryLossLands) {
  LockstepFlight f({"esc-silent@3"});
  f.run_to(16.0);
  const auto& fs = f.config().failsafe;
  const double land = first_tick_after(3.0 - 1e-9 * kTick + 1e-9 * fs.esc_silence_ns);
  expect_events(f, {{VehicleMode::kLand, FailsafeReason::kEscSilent, land},
                    {VehicleMode::kLanded, FailsafeReason::kNone, land + 1e-9 * fs.land_duration_ns}});
  expect_hover_then_descent(f, land, land, 1.0);
}

// Motor 2's ESC never reports: its silence counts from the arm time (the first attitude cycle).
TEST(FailsafeLockstep, AMotorThatNeverReportedLands) {
  LockstepFlight f({"esc-silent@0/2"});
  f.run_to(6.0);
  const double land = first_tick_after(1e-9 * static_cast<double>(f.config().failsafe.esc_silence_ns));
  expect_events(f, {{VehicleMode::kLand, FailsafeReason::kEscSilent, land}});
  EXPECT_EQ(f.events()[0].source, static_cast<std::uint8_t>(pipeline::Sensor::kEsc));
  EXPECT_LT(f.track().back().p.z(), f.at(0.0).z() - 1.5) << "descending";
  EXPECT_LT(f.max_tilt_deg(), 35.0);
}

// The cell group runs 2 periods per cycle from 3 s: each cycle misses and skips to the boundary
// after its end (3.0, 3.1, 3.2, ...); the max_consecutive_misses-th miss hovers the vehicle in the
// same instant (the attitude group runs after the cell group there).
TEST(FailsafeLockstep, DeadlineMissesHover) {
  LockstepFlight f({"overrun-cell@3+2/2"});
  f.run_to(7.0);
  const auto& fs = f.config().failsafe;
  const double cycle = 2.0 * 1e-9 * static_cast<double>(rates::task_period_ns("cell"));
  const double hover = 3.0 + (fs.max_consecutive_misses - 1) * cycle;
  expect_events(f, {{VehicleMode::kHover, FailsafeReason::kDeadlineMisses, hover},
                    {VehicleMode::kLand, FailsafeReason::kNone, hover + 1e-9 * fs.hover_before_land_ns}});
  EXPECT_EQ(f.events()[0].source, static_cast<std::uint8_t>(f.stack().group_index("cell")));
}

// Fewer misses in a row than the limit (the map group slow for two cycles) is no failsafe.
TEST(FailsafeLockstep, ShortOverrunIsToleratedAndCounted) {
  LockstepFlight f({"overrun-map@3+0.2/1.5"});
  f.run_to(8.0);
  EXPECT_TRUE(f.events().empty());
  EXPECT_EQ(f.stack().state().mode.load(), VehicleMode::kNominal);
}

// The reference vehicle (no IMU, no ESC bus) takes the same chain through command_reference().
TEST(FailsafeLockstep, ReferenceVehicleLidarSilenceLands) {
  LockstepFlight f({"lidar-silent@2"}, /*quadrotor=*/false);
  f.run_to(17.0);
  const auto& fs = f.config().failsafe;
  const double hover = first_tick_after(2.0 - 1e-9 * kFrame + 1e-9 * fs.lidar_silence_ns);
  const double land = hover + 1e-9 * fs.hover_before_land_ns;
  expect_events(f, {{VehicleMode::kHover, FailsafeReason::kLidarSilent, hover},
                    {VehicleMode::kLand, FailsafeReason::kNone, land},
                    {VehicleMode::kLanded, FailsafeReason::kNone, land + 1e-9 * fs.land_duration_ns}});
  expect_hover_then_descent(f, hover, land, 1.0);
}

// The quadrotor's ESC bus is the robot's DroneCAN bus over the SITL's CAN transport: a nominal
// flight puts every command on the bus, each confirmed, taken by the ESC nodes and answered with
// one Status per motor.
TEST(FailsafeLockstep, NominalFlightRunsTheCanPath) {
  LockstepFlight f({});
  f.run_to(2.0);
  const nlohmann::json r = f.report();
  const auto& b = r["esc_bus"];
  const std::uint64_t ticks = static_cast<std::uint64_t>(std::llround(2.0 / (1e-9 * kTick)));
  EXPECT_NEAR(b["accepted"].get<double>(), static_cast<double>(ticks), 1.0) << "one command a tick";
  EXPECT_EQ(b["sent"], b["accepted"]);
  EXPECT_EQ(b["confirmed"], b["sent"]);
  EXPECT_EQ(b["dropped_superseded"], 0);
  EXPECT_EQ(b["dropped_stale"], 0);
  EXPECT_EQ(r["esc_nodes"]["rx_rejected"], 0);
  // The ESCs take each command at the next physics tick (the last one not yet), and the bus gets
  // their Status in the same tick's poll: one per motor for every command they took.
  const std::uint64_t motors = pipeline_config(f.config(), Vec3::Zero()).motors.count;
  const std::uint64_t taken = r["esc_nodes"]["commands"].get<std::uint64_t>();
  EXPECT_EQ(taken + 1, b["sent"].get<std::uint64_t>());
  EXPECT_EQ(b["status_received"].get<std::uint64_t>(), taken * motors);
}

// Bus-off for 0.1 s (a controller that restarts itself after 100 ms): each tick's command is
// refused by the stopped queue and superseded by the next one, never sent late; ESC telemetry
// pauses for less than the ESC silence limit, so the flight goes on; both error frames counted.
TEST(FailsafeLockstep, ShortCanBusOffIsCountedAndFlown) {
  LockstepFlight f({"can-bus-off@3+0.1"});
  f.run_to(3.05);
  EXPECT_TRUE(f.report()["esc_bus"]["bus_off"].get<bool>()) << "the bus reports bus-off";
  f.run_to(8.0);
  EXPECT_TRUE(f.events().empty());
  EXPECT_EQ(f.stack().state().mode.load(), VehicleMode::kNominal);
  const nlohmann::json r = f.report();
  const auto& b = r["esc_bus"];
  const std::uint64_t refused = static_cast<std::uint64_t>(std::llround(0.1 / (1e-9 * kTick)));  // 3.0 .. 3.0975
  EXPECT_FALSE(b["bus_off"].get<bool>()) << "cleared by the restart";
  EXPECT_EQ(b["bus_off_events"], 1);
  EXPECT_EQ(r["can"]["restarts"], 1);
  EXPECT_EQ(r["can"]["writes_bus_off"].get<std::uint64_t>(), refused);
  EXPECT_EQ(b["write_retries"].get<std::uint64_t>(), refused);
  EXPECT_EQ(b["dropped_superseded"].get<std::uint64_t>(), refused);
  EXPECT_EQ(b["dropped_stale"], 0) << "superseded first, never left to go stale";
  EXPECT_EQ(b["sent"].get<std::uint64_t>() + refused, b["accepted"].get<std::uint64_t>());
  EXPECT_EQ(r["esc_nodes"]["rx_rejected"], 0) << "no transfer-ID gap after the restart";
  EXPECT_GT(f.at(8.0).x() - f.at(0.0).x(), 2.5) << "flies on toward the goal";
}

// Bus-off for 0.5 s: ESC telemetry stops with it, so the monitor lands at the ESC silence limit
// (its last Status came one tick before the bus-off); the motors hold their last command until
// the controller restarts at 3.5 s; then the commands reach them again and the landing is flown
// under control: level again, descending at the landing speed, down on the ground.
TEST(FailsafeLockstep, CanBusOffLandsAtTheEscSilenceLimitAndRecovers) {
  LockstepFlight f({"can-bus-off@3+0.5"});
  f.run_to(15.0);
  const auto& fs = f.config().failsafe;
  const double land = first_tick_after(3.0 - 1e-9 * kTick + 1e-9 * fs.esc_silence_ns);
  expect_events(f, {{VehicleMode::kLand, FailsafeReason::kEscSilent, land},
                    {VehicleMode::kLanded, FailsafeReason::kNone, land + 1e-9 * fs.land_duration_ns}});
  const nlohmann::json r = f.report();
  EXPECT_EQ(r["esc_bus"]["bus_off_events"], 1);
  EXPECT_EQ(r["can"]["restarts"], 1);
  EXPECT_EQ(r["esc_bus"]["dropped_superseded"].get<std::uint64_t>(),
            static_cast<std::uint64_t>(std::llround(0.5 / (1e-9 * kTick))));
  EXPECT_EQ(r["esc_nodes"]["rx_rejected"], 0);
  EXPECT_LT(f.max_tilt_deg(3.0, 3.5), 90.0) << "the held command tilts it, never over";
  EXPECT_LT(f.max_tilt_deg(4.5, 15.0), 10.0) << "level once the commands are back";
  const pipeline::PipelineConfig pc = pipeline_config(f.config(), Vec3::Zero());
  EXPECT_NEAR(f.at(5.5).z() - f.at(6.5).z(), pc.landing_speed * 1.0, 0.12) << "descent rate";
  EXPECT_LT((f.at(6.5) - f.at(4.5)).head<2>().norm(), 1.0) << "descends in place";
  EXPECT_LT(f.track().back().p.z(), pc.ground_z + 0.15) << "on the ground";
}

// A fraction of the CAN writes fails with ENOBUFS for 3 s: each refused write is one command
// dropped, superseded by the next tick's (none is sent late), telemetry keeps coming, the flight
// goes on.
TEST(FailsafeLockstep, EnobufsStormIsCountedAndFlown) {
  LockstepFlight f({"can-enobufs@3+3/0.3"});
  f.run_to(8.0);
  EXPECT_TRUE(f.events().empty());
  const nlohmann::json r = f.report();
  const auto& b = r["esc_bus"];
  const std::uint64_t refused = r["can"]["enobufs"].get<std::uint64_t>();
  const double window = 3.0 / (1e-9 * kTick);  // one write a tick while it lasts
  EXPECT_NEAR(static_cast<double>(refused) / window, 0.3, 0.05);
  EXPECT_EQ(b["write_retries"].get<std::uint64_t>(), refused);
  EXPECT_EQ(b["dropped_superseded"].get<std::uint64_t>(), refused);
  EXPECT_EQ(b["dropped_stale"], 0);
  EXPECT_EQ(b["sent"].get<std::uint64_t>() + refused, b["accepted"].get<std::uint64_t>());
  EXPECT_EQ(r["esc_nodes"]["rx_rejected"], 0);
  EXPECT_GT(f.at(8.0).x() - f.at(0.0).x(), 2.5) << "flies on toward the goal";
}

// The sensors' clock steps by `step_s` at 3 s (one time source for the LiDAR packet stamps and the
// odometry stamps, as a PTP or GPS re-sync). The LiDAR link drops the first packets off their
// arrival time, the next re-anchors its offset, the frames go on (no LiDAR silence). The odometry
// check rejects the first messages as stale, the next is the time step: re-anchored (the stream is
// accepted again, nothing stuck) and an integrity fault, since an estimator whose clock jumped is
// not to be trusted: hover in that tick, then land, holding on the re-anchored odometry.
void expect_clock_step(const std::string& spec, double step_s) {
  LockstepFlight f({spec});
  f.run_to(19.0);
  const auto& fs = f.config().failsafe;
  const hal::odometry_udp::StreamLimits odo;  // the stream check's own limits
  const hal::SensorClockLimits lidar = hal::livox::FrameAssembler::kSensorClock;
  const double hover = 3.0 + (odo.time_step_confirm - 1) * 1e-9 * static_cast<double>(kTick);  // one message a tick
  const double land = hover + 1e-9 * fs.hover_before_land_ns;
  expect_events(f, {{VehicleMode::kHover, FailsafeReason::kSensorFault, hover},
                    {VehicleMode::kLand, FailsafeReason::kNone, land},
                    {VehicleMode::kLanded, FailsafeReason::kNone, land + 1e-9 * fs.land_duration_ns}});
  EXPECT_EQ(f.events()[0].source, static_cast<std::uint8_t>(pipeline::Sensor::kOdometry));
  const nlohmann::json r = f.report();
  const auto& o = r["odometry_link"];
  EXPECT_EQ(o["rejected"]["stale"].get<std::uint64_t>(), odo.time_step_confirm - 1) << spec;
  EXPECT_EQ(o["rejected"]["time_step"], 1);
  // The SITL stamps its odometry at its send time: the re-anchored offset is the step exactly.
  EXPECT_EQ(o["time_offset_ns"].get<std::int64_t>(), -std::llround(step_s * 1e9));
  EXPECT_EQ(o["last_time_step_ns"].get<std::int64_t>(), std::llround(step_s * 1e9));
  EXPECT_EQ(o["accepted"].get<std::uint64_t>() + odo.time_step_confirm, o["sent"].get<std::uint64_t>())
      << "every later message accepted again";
  const auto& l = r["lidar_link"];
  EXPECT_EQ(l["time_steps"], 1);
  EXPECT_EQ(l["packets_time_suspect"].get<std::uint64_t>(), lidar.confirm - 1);
  // A packet arrives after its last point: the step is known to within a packet's span.
  EXPECT_NEAR(1e-9 * l["last_time_step_ns"].get<double>(), step_s, 1e-9 * static_cast<double>(lidar.agree_ns));
  EXPECT_EQ(l["points_late"], 0);
  EXPECT_EQ(l["time_resets"], 0);
  EXPECT_EQ(l["frames_published"].get<std::uint64_t>(), static_cast<std::uint64_t>(std::llround(19.0 / (1e-9 * kFrame))) + 1)
      << "one frame a LiDAR tick, none lost";
  expect_hover_then_descent(f, hover, land, 1.0);
}

TEST(FailsafeLockstep, ClockStepForwardIsReanchoredAndHovers) { expect_clock_step("clock-step@3/2", 2.0); }
TEST(FailsafeLockstep, ClockStepBackwardIsReanchoredAndHovers) { expect_clock_step("clock-step@3/-2", -2.0); }
// Backward by less than the LiDAR assembler's one-second reset: before the sensor clock was
// re-anchored, every point was late until sensor time caught up.
TEST(FailsafeLockstep, SmallClockStepBackwardIsReanchoredAndHovers) {
  expect_clock_step("clock-step@3/-0.3", -0.3);
}

// Same faults, same flight: the lockstep run is deterministic to the bit.
TEST(FailsafeLockstep, Deterministic) {
  LockstepFlight a({"lidar-silent@3"}), b({"lidar-silent@3"});
  a.run_to(8.0);
  b.run_to(8.0);
  ASSERT_EQ(a.track().size(), b.track().size());
  for (std::size_t i = 0; i < a.track().size(); ++i) EXPECT_EQ(a.track()[i].p, b.track()[i].p) << i;
}

}  // namespace
}  // namespace irbl::app
