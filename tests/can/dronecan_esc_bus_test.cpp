// DroneCanEscBus on the in-process loopback fake: ordering and encoding on the wire (checked
// against the spec's RawCommand vector, B3), deadlines, ENOBUFS retry, in-flight limit, write
// errors, error frames, interface down + re-open, and ESC telemetry timeouts feeding the
// FailsafeMonitor (Sensor::kEsc) so one silent ESC trips kEscSilent.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "alloc_guard.hpp"
#include "fake_can_bus.hpp"
#include "irbl/dronecan/messages.hpp"
#include "irbl/dronecan/reassembler.hpp"
#include "irbl/dronecan/tail_byte.hpp"
#include "irbl/dronecan/transfer_encoder.hpp"
#include "irbl/hal/linux/dronecan_esc_bus.hpp"
#include "irbl/pipeline/failsafe_monitor.hpp"

namespace irbl::test {
namespace {

namespace dc = irbl::dronecan;
constexpr std::int64_t kMs = 1'000'000;

// A test ESC node: answers each RawCommand with one Status per commanded motor (node 20 + index),
// unless that motor is in `silent`.
struct FakeEscNode {
  explicit FakeEscNode(FakeCanBus& bus) : t(bus) {
    (void)t.open();
    (void)rx.accept_type({dc::TransferKind::kMessage, dc::kRawCommandId, dc::kRawCommandSignature, 35});
  }
  void poll() {
    if (!t.is_open() && t.open() != hal::CanIoStatus::kOk) return;
    hal::CanRxEvent ev;
    while (true) {
      const auto s = t.read(ev);
      if (s == hal::CanIoStatus::kDown) { t.close(); return; }
      if (s != hal::CanIoStatus::kOk) return;
      if (ev.kind != hal::CanRxEvent::Kind::kFrame || rx.accept(ev.frame, t.now_ns()) != dc::RxResult::kComplete) continue;
      dc::RawCommand rc;
      if (dc::decode_raw_command(rx.transfer().payload, rc) != dc::CodecError::kOk) continue;
      commands.push_back(rc);
      for (std::uint8_t i = 0; i < rc.count; ++i) {
        if ((silent >> i) & 1U) continue;
        dc::EscStatus st{7, 16.0F, 1.5F, 300.0F, rc.cmd[i], 10, i};
        std::array<std::uint8_t, dc::kEscStatusSize> p{};
        std::size_t size = 0;
        (void)dc::encode_esc_status(st, p, size);
        std::array<hal::CanFrame, 3> f{};
        std::size_t n = 0;
        (void)dc::encode_transfer({dc::CanId{16, dc::TransferKind::kMessage, dc::kEscStatusId,
                                             static_cast<std::uint8_t>(20 + i), 0, 0},
                                   tid[i], dc::kEscStatusSignature},
                                  p, f, n);
        tid[i] = static_cast<std::uint8_t>((tid[i] + 1) & 31);
        for (std::size_t k = 0; k < n; ++k) (void)t.write(f[k]);
      }
    }
  }
  FakeCanTransport t;
  dc::Reassembler rx;
  std::vector<dc::RawCommand> commands;
  std::uint32_t silent = 0;
  std::array<std::uint8_t, 8> tid{};
};

hal::EscCommand command(std::int64_t now, float a, float b, float c, float d, std::int64_t deadline_ms = 3) {
  hal::EscCommand cmd;
  cmd.stamp_ns = now;
  cmd.deadline_ns = now + deadline_ms * kMs;
  cmd.motor_count = 4;
  cmd.throttle = {a, b, c, d};
  return cmd;
}

std::uint64_t outcomes(const hal::EscBusStats& s) {
  return s.sent + s.dropped_stale + s.dropped_partial + s.dropped_bus_down + s.dropped_queue_full +
         s.dropped_superseded + s.failed_write +
         s.in_queue;
}

class EscBusTest : public ::testing::Test {
 protected:
  FakeCanBus bus;
  FakeCanTransport flight_t{bus};
  hal::DroneCanEscBus esc{flight_t, hal::DroneCanEscBusConfig{}};
};

TEST_F(EscBusTest, WireBytesMatchSpecVector) {
  FakeEscNode node(bus);
  ASSERT_TRUE(esc.start());
  // round(t * 8191) = 1000, 2000, 3000, 4000: the spec's first RawCommand vector (TID 0, node 10).
  ASSERT_EQ(esc.send(command(bus.now, 1000.F / 8191.F, 2000.F / 8191.F, 3000.F / 8191.F, 4000.F / 8191.F)),
            hal::EscSendStatus::kQueued);
  esc.poll();
  ASSERT_EQ(bus.wire.size(), 1U);
  EXPECT_EQ(bus.wire[0].id, 0x1004060AU);
  const std::array<std::uint8_t, 8> want{0xe8, 0x0f, 0x40, 0x7b, 0x82, 0xe8, 0x0f, 0xc0};
  ASSERT_EQ(bus.wire[0].len, 8);
  for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(bus.wire[0].data[i], want[i]) << i;
  const auto s = esc.stats();
  EXPECT_EQ(s.sent, 1U);
  EXPECT_EQ(s.confirmed, 1U);
  EXPECT_EQ(esc.confirm_latency().count(), 1U);
}

TEST_F(EscBusTest, ClosedLoopTelemetryAndAccounting) {
  FakeEscNode node(bus);
  ASSERT_TRUE(esc.start());
  for (int k = 0; k < 400; ++k) {  // 1 s at 400 Hz
    const float th = 0.1F + 0.001F * static_cast<float>(k);
    ASSERT_EQ(esc.send(command(bus.now, th, th, th, th)), hal::EscSendStatus::kQueued);
    esc.poll();
    node.poll();
    esc.poll();
    bus.now += 2'500'000;
  }
  const auto s = esc.stats();
  EXPECT_EQ(s.accepted, 400U);
  EXPECT_EQ(s.sent, 400U);
  EXPECT_EQ(s.confirmed, 400U);
  EXPECT_EQ(node.commands.size(), 400U);
  EXPECT_EQ(s.status_received, 1600U);
  EXPECT_EQ(s.rx_rejected, 0U);
  EXPECT_EQ(outcomes(s), s.accepted);
  // Telemetry: the fake ESC echoes the command value as rpm; Status temperature 300 K.
  const hal::EscTelemetry m2 = esc.telemetry(2);
  EXPECT_EQ(m2.rpm, static_cast<float>(node.commands.back().cmd[2]));
  EXPECT_FLOAT_EQ(m2.temperature_c, 300.0F - 273.15F);
  EXPECT_EQ(m2.voltage, 16.0F);
  EXPECT_EQ(m2.error_count, 7U);
  EXPECT_FALSE(esc.faults(bus.now).any());
}

// Motor i drives RawCommand slot esc_index[i] and reads the Status its ESC reports for that slot
// (the fake ESC reports slot k with rpm = cmd[k]); a slot no motor uses gets 0 and its Status is
// counted, not taken for a motor's.
TEST(EscBusMap, MotorsDriveAndReadTheirMappedSlots) {
  FakeCanBus bus;
  FakeCanTransport flight_t{bus};
  hal::DroneCanEscBusConfig cfg;
  cfg.esc_index = {5, 0, 3, 1, 0, 0, 0, 0};
  hal::DroneCanEscBus esc{flight_t, cfg};
  ASSERT_EQ(esc.config_error(), nullptr);
  FakeEscNode node(bus);
  ASSERT_TRUE(esc.start());
  const std::array<float, 4> th{0.1F, 0.2F, 0.3F, 0.4F};
  ASSERT_EQ(esc.send(command(bus.now, th[0], th[1], th[2], th[3])), hal::EscSendStatus::kQueued);
  esc.poll();
  node.poll();
  esc.poll();
  ASSERT_EQ(node.commands.size(), 1U);
  const dc::RawCommand& rc = node.commands[0];
  ASSERT_EQ(rc.count, 6U);  // slots 0..5
  const std::array<std::int16_t, 6> want{dc::throttle_to_raw(th[1]), dc::throttle_to_raw(th[3]), 0,
                                         dc::throttle_to_raw(th[2]), 0, dc::throttle_to_raw(th[0])};
  for (std::size_t k = 0; k < want.size(); ++k) EXPECT_EQ(rc.cmd[k], want[k]) << k;
  for (std::uint8_t m = 0; m < 4; ++m) {
    EXPECT_EQ(esc.telemetry(m).rpm, static_cast<float>(dc::throttle_to_raw(th[m]))) << int(m);
  }
  const auto s = esc.stats();
  EXPECT_EQ(s.status_received, 4U);
  EXPECT_EQ(s.status_unmapped, 2U);  // slots 2 and 4
  EXPECT_EQ(s.status_bad, 0U);
}

TEST(EscBusMap, AMapThatCannotDriveTheMotorsIsAConfigError) {
  FakeCanBus bus;
  FakeCanTransport flight_t{bus};
  const auto error = [&](std::array<std::uint8_t, 8> map, std::uint8_t motors) {
    hal::DroneCanEscBusConfig cfg;
    cfg.esc_index = map;
    cfg.motor_count = motors;
    hal::DroneCanEscBus esc{flight_t, cfg};
    const bool started = esc.start();
    EXPECT_EQ(started, esc.config_error() == nullptr);
    if (!started) {
      EXPECT_EQ(esc.send(command(bus.now, 0.1F, 0.1F, 0.1F, 0.1F)), hal::EscSendStatus::kBusDown);
      bus.now += 1'000 * kMs;
      esc.poll();  // never re-opened
      EXPECT_FALSE(esc.up());
    }
    return esc.config_error() != nullptr;
  };
  EXPECT_FALSE(error({0, 1, 2, 3, 0, 0, 0, 0}, 4));
  EXPECT_FALSE(error({19, 7, 2, 3, 3, 3, 3, 3}, 4));  // entries past motor_count are not used
  EXPECT_TRUE(error({0, 1, 1, 3, 0, 0, 0, 0}, 4));    // one ESC for two motors
  EXPECT_TRUE(error({0, 1, 20, 3, 0, 0, 0, 0}, 4));   // RawCommand has 20 slots
  EXPECT_TRUE(error({0, 1, 2, 3, 4, 5, 6, 7}, 9));    // more motors than kMaxMotors
}

TEST_F(EscBusTest, StaleCommandsAreDroppedNeverSentLate) {
  ASSERT_TRUE(esc.start());
  ASSERT_EQ(esc.send(command(bus.now, 0.5F, 0.5F, 0.5F, 0.5F, 1)), hal::EscSendStatus::kQueued);
  bus.now += 2 * kMs;  // the I/O poll runs late: past the 1 ms deadline
  esc.poll();
  EXPECT_TRUE(bus.wire.empty());
  const auto s = esc.stats();
  EXPECT_EQ(s.dropped_stale, 1U);
  EXPECT_EQ(s.sent, 0U);
  EXPECT_EQ(outcomes(s), s.accepted);
  // A command already past its deadline is refused at send().
  hal::EscCommand late = command(bus.now, 0.1F, 0.1F, 0.1F, 0.1F);
  late.deadline_ns = late.stamp_ns;
  EXPECT_EQ(esc.send(late), hal::EscSendStatus::kStale);
  EXPECT_EQ(esc.stats().rejected_stale, 1U);
}

TEST_F(EscBusTest, EnobufsMeansRetryNextCycle) {
  ASSERT_TRUE(esc.start());
  bus.tx_budget = 0;  // kernel queue full
  ASSERT_EQ(esc.send(command(bus.now, 0.2F, 0.2F, 0.2F, 0.2F)), hal::EscSendStatus::kQueued);
  esc.poll();
  esc.poll();
  EXPECT_TRUE(bus.wire.empty());
  EXPECT_EQ(esc.stats().write_retries, 2U);
  bus.tx_budget = -1;
  bus.now += kMs;
  esc.poll();
  EXPECT_EQ(bus.wire.size(), 1U);
  EXPECT_EQ(esc.stats().sent, 1U);
}

// ENOBUFS on one cycle's command: the next cycle's supersedes it (counted) and goes out alone, so
// the ESCs never get a command a cycle late.
TEST_F(EscBusTest, EnobufsCommandIsSupersededByTheNextCycles) {
  ASSERT_TRUE(esc.start());
  bus.tx_budget = 0;
  ASSERT_EQ(esc.send(command(bus.now, 0.2F, 0.2F, 0.2F, 0.2F)), hal::EscSendStatus::kQueued);
  esc.poll();
  EXPECT_TRUE(bus.wire.empty());
  bus.tx_budget = -1;
  bus.now += 2'500'000;
  ASSERT_EQ(esc.send(command(bus.now, 0.6F, 0.6F, 0.6F, 0.6F)), hal::EscSendStatus::kQueued);
  esc.poll();
  ASSERT_EQ(bus.wire.size(), 1U);
  dc::Reassembler rx{dc::ReassemblerConfig{}};
  (void)rx.accept_type({dc::TransferKind::kMessage, dc::kRawCommandId, dc::kRawCommandSignature, 35});
  ASSERT_EQ(rx.accept(bus.wire[0], bus.now), dc::RxResult::kComplete);
  dc::RawCommand rc;
  ASSERT_EQ(dc::decode_raw_command(rx.transfer().payload, rc), dc::CodecError::kOk);
  EXPECT_EQ(rc.cmd[0], dc::throttle_to_raw(0.6F)) << "the newer command";
  const auto s = esc.stats();
  EXPECT_EQ(s.write_retries, 1U);
  EXPECT_EQ(s.dropped_superseded, 1U);
  EXPECT_EQ(s.sent, 1U);
  EXPECT_EQ(outcomes(s), s.accepted);
}

// Twenty cycles refused by ENOBUFS (a gap a receiver would read as a stale transfer ID if the
// TIDs had been given at send()): the next command on the bus carries the next TID, and an ESC
// takes it.
TEST_F(EscBusTest, TransferIdsCountTransfersOnTheBusNotCommandsDropped) {
  FakeEscNode node(bus);
  ASSERT_TRUE(esc.start());
  const auto cycle = [&] {
    ASSERT_EQ(esc.send(command(bus.now, 0.3F, 0.3F, 0.3F, 0.3F)), hal::EscSendStatus::kQueued);
    esc.poll();
    node.poll();
    bus.now += 2'500'000;
  };
  cycle();
  bus.tx_budget = 0;
  for (int k = 0; k < 20; ++k) cycle();
  bus.tx_budget = -1;
  cycle();
  std::vector<std::uint8_t> tids;  // of the RawCommands on the wire (the rest is the ESCs' Status)
  for (const hal::CanFrame& f : bus.wire) {
    if (f.id == bus.wire[0].id) tids.push_back(dc::TailByte::decode(f.data[f.len - 1]).transfer_id);
  }
  EXPECT_EQ(tids, (std::vector<std::uint8_t>{0, 1}));
  EXPECT_EQ(node.commands.size(), 2U) << "the ESC took the command after the gap";
  EXPECT_EQ(esc.stats().dropped_superseded, 20U);
}

TEST_F(EscBusTest, AtMostMaxInFlightUnconfirmedFrames) {
  flight_t.echo_own = false;  // no confirmations: the bus may not put more than 2 frames in flight
  ASSERT_TRUE(esc.start());
  for (int k = 0; k < 5; ++k) {  // one command a cycle, each polled
    ASSERT_EQ(esc.send(command(bus.now, 0.3F, 0.3F, 0.3F, 0.3F, 200)), hal::EscSendStatus::kQueued);
    esc.poll();
  }
  EXPECT_EQ(bus.wire.size(), 2U);
  // The third and fourth waited for a place and were superseded by the next; the fifth waits.
  EXPECT_EQ(esc.stats().dropped_superseded, 2U);
  bus.now += 60 * kMs;  // past confirm_timeout: the places are freed and counted
  esc.poll();
  EXPECT_EQ(bus.wire.size(), 3U);
  EXPECT_EQ(esc.stats().confirm_timeouts, 1U);
  EXPECT_EQ(esc.stats().confirmed, 0U);
  EXPECT_EQ(outcomes(esc.stats()), esc.stats().accepted);
}

// Several commands between two polls: only the newest goes out.
TEST_F(EscBusTest, ABurstBetweenPollsSendsOnlyTheNewest) {
  ASSERT_TRUE(esc.start());
  for (int k = 0; k < 4; ++k) ASSERT_EQ(esc.send(command(bus.now, 0.3F, 0.3F, 0.3F, 0.3F)), hal::EscSendStatus::kQueued);
  esc.poll();
  EXPECT_EQ(bus.wire.size(), 1U);
  EXPECT_EQ(esc.stats().dropped_superseded, 3U);
  EXPECT_EQ(outcomes(esc.stats()), esc.stats().accepted);
}

TEST_F(EscBusTest, WriteErrorFailsTheCommandAndIsCounted) {
  ASSERT_TRUE(esc.start());
  bus.fail_next_writes = 1;
  ASSERT_EQ(esc.send(command(bus.now, 0.3F, 0.3F, 0.3F, 0.3F)), hal::EscSendStatus::kQueued);
  esc.poll();
  ASSERT_EQ(esc.send(command(bus.now, 0.4F, 0.4F, 0.4F, 0.4F)), hal::EscSendStatus::kQueued);
  esc.poll();
  const auto s = esc.stats();
  EXPECT_EQ(s.failed_write, 1U);
  EXPECT_EQ(s.sent, 1U);
  EXPECT_EQ(outcomes(s), s.accepted);
}

TEST_F(EscBusTest, HandoffFullIsRefusedAtSend) {
  ASSERT_TRUE(esc.start());
  int queued = 0, full = 0;
  for (int k = 0; k < 40; ++k) {
    const auto r = esc.send(command(bus.now, 0.3F, 0.3F, 0.3F, 0.3F));
    queued += r == hal::EscSendStatus::kQueued;
    full += r == hal::EscSendStatus::kQueueFull;
  }
  EXPECT_EQ(queued, 16);  // the SPSC hand-off's capacity
  EXPECT_EQ(full, 24);
  EXPECT_EQ(esc.stats().rejected_queue_full, 24U);
}

TEST_F(EscBusTest, BusOffAndErrorPassiveFromErrorFrames) {
  ASSERT_TRUE(esc.start());
  bus.inject_errors({false, true, true, false});
  esc.poll();
  auto f = esc.faults(bus.now);
  EXPECT_TRUE(f.bus_off);
  EXPECT_TRUE(f.error_passive);
  EXPECT_EQ(esc.stats().bus_off_events, 1U);
  bus.inject_errors({false, false, false, true});  // controller restarted
  esc.poll();
  f = esc.faults(bus.now);
  EXPECT_FALSE(f.bus_off);
  EXPECT_FALSE(f.error_passive);
  bus.inject_errors({true, false, false, false});
  esc.poll();
  EXPECT_EQ(esc.stats().tx_timeout_events, 1U);
}

// Runs the closed loop for `ms` at 400 Hz, feeding the failsafe like the attitude group would.
void run_loop(FakeCanBus& bus, hal::DroneCanEscBus& esc, FakeEscNode& node, pipeline::FailsafeMonitor& fm, int ms,
              std::uint64_t* refused_down = nullptr) {
  for (int k = 0; k < ms * 2 / 5; ++k) {
    if (esc.send(command(bus.now, 0.4F, 0.4F, 0.4F, 0.4F)) == hal::EscSendStatus::kBusDown && refused_down) ++*refused_down;
    esc.poll();
    node.poll();
    esc.poll();
    const std::int64_t oldest = esc.oldest_motor_stamp_ns();
    if (oldest > 0) fm.on_sensor(pipeline::Sensor::kEsc, oldest);
    for (pipeline::Sensor s : {pipeline::Sensor::kLidar, pipeline::Sensor::kImu, pipeline::Sensor::kOdometry})
      fm.on_sensor(s, bus.now);
    (void)fm.update(bus.now);
    bus.now += 2'500'000;
  }
}

TEST_F(EscBusTest, SilentEscRaisesFaultAndFailsafe) {
  FakeEscNode node(bus);
  pipeline::FailsafeMonitor fm;  // esc_silence_ns 200 ms
  ASSERT_TRUE(esc.start());
  fm.arm(bus.now);
  run_loop(bus, esc, node, fm, 500);
  EXPECT_EQ(esc.faults(bus.now).silent_motors, 0U);
  EXPECT_EQ(fm.mode(), pipeline::VehicleMode::kNominal);
  node.silent = 1U << 2;  // ESC 2 stops answering
  run_loop(bus, esc, node, fm, 150);
  EXPECT_EQ(esc.faults(bus.now).silent_motors, 1U << 2);  // 150 ms > telemetry_timeout 100 ms
  EXPECT_EQ(fm.mode(), pipeline::VehicleMode::kNominal);  // not yet 200 ms
  run_loop(bus, esc, node, fm, 100);
  EXPECT_EQ(fm.mode(), pipeline::VehicleMode::kLand);  // ESC loss lands at once (failsafe_monitor.cpp)
  ASSERT_GT(fm.events().size(), 0U);
  EXPECT_EQ(fm.events().newest()->reason, pipeline::FailsafeReason::kEscSilent);
}

TEST_F(EscBusTest, InterfaceDownThenReopenedAndRecovered) {
  FakeEscNode node(bus);
  pipeline::FailsafeMonitor fm;
  ASSERT_TRUE(esc.start());
  fm.arm(bus.now);
  run_loop(bus, esc, node, fm, 200);
  ASSERT_FALSE(esc.faults(bus.now).any());
  bus.set_link(false);  // `ip link set vcan0 down`
  std::uint64_t refused = 0;
  run_loop(bus, esc, node, fm, 300, &refused);
  auto f = esc.faults(bus.now);
  EXPECT_TRUE(f.bus_down);
  EXPECT_EQ(f.silent_motors, 0xFU);
  EXPECT_GT(refused, 0U);
  EXPECT_EQ(esc.stats().down_events, 1U);
  EXPECT_GT(esc.stats().reopen_failed, 0U);
  EXPECT_EQ(fm.mode(), pipeline::VehicleMode::kLand);  // the executive's failsafe saw it
  EXPECT_EQ(fm.events().newest()->reason, pipeline::FailsafeReason::kEscSilent);
  bus.set_link(true);
  run_loop(bus, esc, node, fm, 300, &refused);  // refused until the next re-open attempt
  f = esc.faults(bus.now);
  EXPECT_FALSE(f.any());  // re-opened, telemetry flowing again
  EXPECT_EQ(esc.stats().reopen_ok, 1U);
  const auto s = esc.stats();
  EXPECT_EQ(outcomes(s), s.accepted);
  EXPECT_EQ(s.rejected_bus_down, refused);
}

}  // namespace
}  // namespace irbl::test

namespace irbl::test {
namespace {

TEST(EscBusRt, RtSideNeverAllocates) {
  FakeCanBus bus;
  FakeCanTransport t(bus);
  hal::DroneCanEscBus esc(t, hal::DroneCanEscBusConfig{});
  ASSERT_TRUE(esc.start());
  std::uint64_t rt_allocs = 0;
  for (int k = 0; k < 1000; ++k) {
    {
      AllocGuard g;  // what the attitude group calls: send, telemetry, faults, oldest stamp
      (void)esc.send(command(bus.now, 0.4F, 0.4F, 0.4F, 0.4F));
      (void)esc.telemetry(1);
      (void)esc.faults(bus.now);
      (void)esc.oldest_motor_stamp_ns();
      rt_allocs += g.allocations();
    }
    esc.poll();  // the I/O side (the fake's deques allocate; the real transport does not)
    bus.now += 2'500'000;
  }
  EXPECT_EQ(rt_allocs, 0U);
  EXPECT_EQ(esc.stats().sent, 1000U);
}

}  // namespace
}  // namespace irbl::test
