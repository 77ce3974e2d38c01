// irbl-esc-sim: a simulated DroneCAN ESC node set on a real CAN interface (vcan0 in the VM rig).
// Each RawCommand (uavcan.equipment.esc.RawCommand, 1030) steps a first-order motor model per
// motor and is answered with one uavcan.equipment.esc.Status (1034) per motor, ESC i speaking as
// node (node-base + i); every node publishes uavcan.protocol.NodeStatus (341) at 1 Hz.
// IDs, layouts: lidar-and-can-protocols.md sec. B (see hal/dronecan).
#include <poll.h>

#include <CLI/CLI.hpp>
#include <array>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <string>

#include "irbl/config/capacities.hpp"
#include "irbl/dronecan/messages.hpp"
#include "irbl/dronecan/reassembler.hpp"
#include "irbl/dronecan/transfer_encoder.hpp"
#include "irbl/hal/linux/socketcan_transport.hpp"
#include "irbl/models/esc_motor_model.hpp"
#include "irbl/models/esc_status_report.hpp"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }
namespace dc = irbl::dronecan;
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"irbl-esc-sim: simulated DroneCAN ESCs answering RawCommand with Status"};
  std::string iface = "vcan0";
  int motors = 4, node_base = 20;
  double duration = 0, tau = 0.05;
  bool quiet = false;
  app.add_option("--iface", iface, "CAN interface")->capture_default_str();
  app.add_option("--motors", motors, "number of ESCs (1..8)")->check(CLI::Range(1, 8))->capture_default_str();
  app.add_option("--node-base", node_base, "node ID of ESC 0 (ESC i = base + i)")->check(CLI::Range(1, 120))->capture_default_str();
  app.add_option("--tau", tau, "motor time constant [s]")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--duration", duration, "stop after this many seconds (0 = until SIGINT/SIGTERM)")->capture_default_str();
  app.add_flag("--quiet", quiet, "no summary line");
  CLI11_PARSE(app, argc, argv);

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  // Kernel filter: RawCommand from any source (type ID bits 23-8, service bit 7; sec. B3).
  const std::array<irbl::hal::SocketCanFilter, 1> filters{
      irbl::hal::SocketCanFilter{static_cast<std::uint32_t>(dc::kRawCommandId) << 8, (0xFFFFU << 8) | 0x80U}};
  irbl::hal::SocketCanTransport t(iface.c_str(), filters, false);
  dc::Reassembler rx;
  (void)rx.accept_type({dc::TransferKind::kMessage, dc::kRawCommandId, dc::kRawCommandSignature, 35});
  irbl::models::EscMotorParams mp;
  mp.tau_s = tau;
  std::array<irbl::models::EscMotorState, irbl::cap::kMaxMotors> state{};
  std::array<std::uint8_t, irbl::cap::kMaxMotors> status_tid{}, node_tid{};
  std::array<std::uint32_t, irbl::cap::kMaxMotors> errors{};
  std::uint64_t commands = 0, status_sent = 0, node_status_sent = 0, write_retries = 0, reopens = 0, rx_rejected = 0;

  const std::int64_t t0 = t.now_ns();
  std::int64_t last_cmd_ns = t0, next_node_status = t0, next_reopen = t0;
  auto send_transfer = [&](std::uint16_t dtid, std::uint64_t sig, std::uint8_t node, std::uint8_t& tid,
                           std::span<const std::uint8_t> p) {
    std::array<irbl::hal::CanFrame, 3> f{};
    std::size_t n = 0;
    if (dc::encode_transfer({dc::CanId{16, dc::TransferKind::kMessage, dtid, node, 0, 0}, tid, sig}, p, f, n) !=
        dc::EncodeError::kOk)
      return false;
    tid = static_cast<std::uint8_t>((tid + 1U) & 31U);
    for (std::size_t k = 0; k < n; ++k) {
      irbl::hal::CanIoStatus s = irbl::hal::CanIoStatus::kWouldBlock;
      for (int attempt = 0; attempt < 50 && s == irbl::hal::CanIoStatus::kWouldBlock; ++attempt) {
        s = t.write(f[k]);
        if (s == irbl::hal::CanIoStatus::kWouldBlock) {
          ++write_retries;
          ::poll(nullptr, 0, 0);
        }
      }
      if (s != irbl::hal::CanIoStatus::kOk) return false;
    }
    return true;
  };

  while (!g_stop.load()) {
    const std::int64_t now = t.now_ns();
    if (duration > 0 && static_cast<double>(now - t0) * 1e-9 >= duration) break;
    if (!t.is_open()) {
      if (now >= next_reopen) {
        next_reopen = now + 100'000'000;
        if (t.link_up() && t.open() == irbl::hal::CanIoStatus::kOk) ++reopens;
      }
      ::poll(nullptr, 0, 10);
      continue;
    }
    pollfd pfd{t.fd(), POLLIN, 0};
    (void)::poll(&pfd, 1, 5);
    irbl::hal::CanRxEvent ev;
    for (int i = 0; i < 64; ++i) {
      const irbl::hal::CanIoStatus s = t.read(ev);
      if (s == irbl::hal::CanIoStatus::kDown) {
        t.close();
        break;
      }
      if (s != irbl::hal::CanIoStatus::kOk) break;
      if (ev.kind != irbl::hal::CanRxEvent::Kind::kFrame) continue;
      const dc::RxResult r = rx.accept(ev.frame, t.now_ns());
      if (r == dc::RxResult::kInProgress) continue;
      if (r != dc::RxResult::kComplete) { ++rx_rejected; continue; }
      dc::RawCommand rc;
      if (dc::decode_raw_command(rx.transfer().payload, rc) != dc::CodecError::kOk) { ++rx_rejected; continue; }
      ++commands;
      const std::int64_t tn = t.now_ns();
      const double dt = static_cast<double>(tn - last_cmd_ns) * 1e-9;
      last_cmd_ns = tn;
      for (int m = 0; m < motors; ++m) {
        const std::int16_t cmd = m < rc.count ? rc.cmd[static_cast<std::size_t>(m)] : std::int16_t{0};
        auto& ms = state[static_cast<std::size_t>(m)];
        irbl::models::step_motor(mp, cmd, dt, ms);
        dc::EscStatus st = irbl::models::esc_status_report(mp, ms, static_cast<std::uint8_t>(m));
        st.error_count = errors[static_cast<std::size_t>(m)];
        std::array<std::uint8_t, dc::kEscStatusSize> p{};
        std::size_t size = 0;
        if (dc::encode_esc_status(st, p, size) == dc::CodecError::kOk &&
            send_transfer(dc::kEscStatusId, dc::kEscStatusSignature, static_cast<std::uint8_t>(node_base + m),
                          status_tid[static_cast<std::size_t>(m)], p))
          ++status_sent;
        else
          ++errors[static_cast<std::size_t>(m)];
      }
    }
    if (t.is_open() && now >= next_node_status) {  // NodeStatus at 1 Hz (DSDL: period <= 1000 ms)
      next_node_status = now + 1'000'000'000;
      for (int m = 0; m < motors; ++m) {
        dc::NodeStatus ns;
        ns.uptime_sec = static_cast<std::uint32_t>((now - t0) / 1'000'000'000);
        std::array<std::uint8_t, dc::kNodeStatusSize> p{};
        std::size_t size = 0;
        if (dc::encode_node_status(ns, p, size) == dc::CodecError::kOk &&
            send_transfer(dc::kNodeStatusId, dc::kNodeStatusSignature, static_cast<std::uint8_t>(node_base + m),
                          node_tid[static_cast<std::size_t>(m)], p))
          ++node_status_sent;
      }
    }
  }
  if (!quiet)
    std::printf("{\"esc_sim\": {\"commands\": %llu, \"status_sent\": %llu, \"node_status_sent\": %llu, "
                "\"write_retries\": %llu, \"reopens\": %llu, \"rx_rejected\": %llu}}\n",
                static_cast<unsigned long long>(commands), static_cast<unsigned long long>(status_sent),
                static_cast<unsigned long long>(node_status_sent), static_cast<unsigned long long>(write_retries),
                static_cast<unsigned long long>(reopens), static_cast<unsigned long long>(rx_rejected));
  return 0;
}
