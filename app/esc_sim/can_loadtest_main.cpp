// irbl-can-loadtest: the flight side of the HIL ESC loop on a real CAN interface. An RT thread
// sends RawCommand at --rate Hz through DroneCanEscBus::send() (enqueue only); the bus's I/O poll
// runs in its own thread (--io thread, woken on the RT grid --io-offset-us after each cycle) or right after
// send() in the RT thread (--io inline). At the end it prints a JSON report: every command
// accounted for (sent / dropped stale / dropped bus down / failed, by counted reason), Status
// received, command latency (enqueue -> own echo, CAN_RAW_RECV_OWN_MSGS) p50/p99/max, and the
// fault raised/recovered times. Exit 1 when the accounting does not add up or an expectation fails.
#include <pthread.h>
#include <time.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>

#include "irbl/hal/linux/dronecan_esc_bus.hpp"
#include "irbl/hal/linux/socketcan_transport.hpp"

namespace {
std::int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"irbl-can-loadtest: RawCommand at a fixed rate to DroneCAN ESCs, with an accounting report"};
  std::string iface = "vcan0", io = "thread", report;
  double rate = 400, duration = 10, deadline_ms = 2.5;
  int motors = 4, io_offset_us = 100, min_status = 0;
  bool expect_fault = false;
  int rt_priority = 0;
  app.add_option("--iface", iface)->capture_default_str();
  app.add_option("--rate", rate, "command rate [Hz]")->check(CLI::Range(1.0, 4000.0))->capture_default_str();
  app.add_option("--duration", duration, "[s]")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--motors", motors)->check(CLI::Range(1, 8))->capture_default_str();
  app.add_option("--deadline-ms", deadline_ms, "a command not on the bus this long after its stamp is dropped")
      ->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--io", io, "thread | inline")->check(CLI::IsMember({"thread", "inline"}))->capture_default_str();
  app.add_option("--io-offset-us", io_offset_us, "I/O thread wake-up after each RT cycle's start")->capture_default_str();
  app.add_option("--min-status", min_status, "fail unless at least this many Status transfers arrived");
  app.add_flag("--expect-fault", expect_fault, "fail unless a fault was raised and then recovered");
  app.add_option("--report", report, "also write the JSON report here");
  app.add_option("--rt-priority", rt_priority, "SCHED_FIFO priority of the RT and I/O threads (0 = normal)")
      ->check(CLI::Range(0, 99));
  CLI11_PARSE(app, argc, argv);

  namespace h = irbl::hal;
  h::DroneCanEscBusConfig cfg;
  cfg.motor_count = static_cast<std::uint8_t>(motors);
  // The bus's filters (Status, NodeStatus, own RawCommand echo) go to the kernel.
  h::SocketCanTransport probe(iface.c_str(), {});
  if (!h::SocketCanTransport::kernel_has_can()) {
    std::fprintf(stderr, "irbl-can-loadtest: this kernel has no PF_CAN (EAFNOSUPPORT)\n");
    return 2;
  }
  std::array<h::SocketCanFilter, 3> kf{};
  {
    h::DroneCanEscBus tmp(probe, cfg);
    const auto f = tmp.filters();
    for (std::size_t i = 0; i < f.size(); ++i) kf[i] = {f[i].id, f[i].mask};
  }
  h::SocketCanTransport t(iface.c_str(), kf);
  h::DroneCanEscBus esc(t, cfg);
  if (!esc.start()) std::fprintf(stderr, "irbl-can-loadtest: %s not up yet (errno %d), retrying\n", iface.c_str(), t.last_errno());

  auto set_fifo = [&](const char* who) {
    if (rt_priority <= 0) return;
    sched_param sp{};
    sp.sched_priority = rt_priority;
    if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) != 0)
      std::fprintf(stderr, "irbl-can-loadtest: SCHED_FIFO %d refused for the %s thread\n", rt_priority, who);
  };
  set_fifo("RT");
  std::atomic<bool> stop{false};
  const bool inline_io = io == "inline";
  std::thread io_thread;
  const auto period = static_cast<std::int64_t>(1e9 / rate);
  const std::int64_t t0 = mono_ns() + 50'000'000;
  if (!inline_io) {
    // The I/O thread wakes on the RT group's grid, io_offset_us after each command is enqueued,
    // and then does every pending syscall in one poll(): one deterministic wake-up per cycle.
    io_thread = std::thread([&] {
      set_fifo("I/O");
      std::int64_t wake = t0 + static_cast<std::int64_t>(io_offset_us) * 1000;
      while (!stop.load(std::memory_order_relaxed)) {
        timespec ts{static_cast<time_t>(wake / 1'000'000'000), static_cast<long>(wake % 1'000'000'000)};
        clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
        esc.poll();
        wake += period;
        const std::int64_t now = mono_ns();
        while (wake < now) wake += period;  // overran: skip to the next grid point
      }
    });
  }

  const auto n_cmds = static_cast<std::int64_t>(std::llround(duration * rate));
  std::uint64_t attempted = 0, queued = 0, refused_full = 0, refused_stale = 0, refused_down = 0;
  std::int64_t fault_raised_ns = -1, fault_recovered_ns = -1;
  std::uint32_t worst_silent = 0;
  std::int64_t wake = t0;
  for (std::int64_t k = 0; k < n_cmds; ++k) {
    timespec ts{static_cast<time_t>(wake / 1'000'000'000), static_cast<long>(wake % 1'000'000'000)};
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
    const std::int64_t now = mono_ns();
    h::EscCommand cmd;
    cmd.stamp_ns = now;
    cmd.deadline_ns = now + static_cast<std::int64_t>(deadline_ms * 1e6);
    cmd.motor_count = static_cast<std::uint8_t>(motors);
    const float th = 0.3F + 0.2F * static_cast<float>(std::sin(static_cast<double>(k) * 0.01));
    for (int m = 0; m < motors; ++m) cmd.throttle[static_cast<std::size_t>(m)] = th;
    ++attempted;
    switch (esc.send(cmd)) {
      case h::EscSendStatus::kQueued: ++queued; break;
      case h::EscSendStatus::kQueueFull: ++refused_full; break;
      case h::EscSendStatus::kStale: ++refused_stale; break;
      case h::EscSendStatus::kBusDown: ++refused_down; break;
    }
    if (inline_io) esc.poll();
    // The executive's view: faults once telemetry has started.
    if (now - t0 > 300'000'000) {
      const h::EscFaults f = esc.faults(now);
      worst_silent |= f.silent_motors;
      if (f.any() && fault_raised_ns < 0) fault_raised_ns = now - t0;
      if (!f.any() && fault_raised_ns >= 0 && fault_recovered_ns < 0) fault_recovered_ns = now - t0;
    }
    wake += period;
  }
  // Let the last commands drain (they either go out or go stale), then stop the I/O side.
  const std::int64_t drain_until = mono_ns() + 50'000'000;
  while (mono_ns() < drain_until) {
    if (inline_io) esc.poll();
    timespec ts{0, 1'000'000};
    nanosleep(&ts, nullptr);
  }
  stop.store(true);
  if (io_thread.joinable()) io_thread.join();
  esc.poll();

  const h::EscBusStats s = esc.stats();
  const auto& lat = esc.confirm_latency();
  const std::uint64_t outcomes =
      s.sent + s.dropped_stale + s.dropped_partial + s.dropped_bus_down + s.dropped_queue_full + s.dropped_superseded +
      s.failed_write + s.in_queue;
  const bool accounting_ok = attempted == queued + refused_full + refused_stale + refused_down &&
                             queued == s.accepted && outcomes == s.accepted && s.confirmed <= s.sent;
  const bool status_ok = s.status_received >= static_cast<std::uint64_t>(min_status);
  const bool fault_ok = !expect_fault || (fault_raised_ns >= 0 && fault_recovered_ns >= 0);
  char buf[2048];
  const int len = std::snprintf(
      buf, sizeof buf,
      "{\"iface\": \"%s\", \"io\": \"%s\", \"rt_priority\": %d, \"rate_hz\": %.0f, \"duration_s\": %.1f, \"motors\": %d,\n"
      " \"commands\": {\"attempted\": %llu, \"queued\": %llu, \"refused_queue_full\": %llu, \"refused_stale\": %llu, "
      "\"refused_bus_down\": %llu,\n  \"sent\": %llu, \"confirmed\": %llu, \"dropped_stale\": %llu, \"dropped_partial\": %llu, "
      "\"dropped_bus_down\": %llu, \"dropped_queue_full\": %llu, \"dropped_superseded\": %llu, \"failed_write\": %llu, "
      "\"in_queue\": %llu},\n"
      " \"io_counters\": {\"write_retries_enobufs_eagain\": %llu, \"write_errors\": %llu, \"confirm_timeouts\": %llu, "
      "\"confirm_mismatch\": %llu, \"down_events\": %llu, \"reopen_ok\": %llu, \"reopen_failed\": %llu, \"bus_off_events\": %llu},\n"
      " \"rx\": {\"frames\": %llu, \"rejected\": %llu, \"status\": %llu, \"status_bad\": %llu, \"node_status\": %llu},\n"
      " \"latency_us\": {\"count\": %llu, \"p50\": %.0f, \"p99\": %.0f, \"max\": %.0f},\n"
      " \"fault\": {\"raised_at_s\": %.3f, \"recovered_at_s\": %.3f, \"silent_motor_mask\": %u},\n"
      " \"ok\": {\"accounting\": %s, \"status\": %s, \"fault\": %s}}\n",
      iface.c_str(), io.c_str(), rt_priority, rate, duration, motors, static_cast<unsigned long long>(attempted),
      static_cast<unsigned long long>(queued), static_cast<unsigned long long>(refused_full),
      static_cast<unsigned long long>(refused_stale), static_cast<unsigned long long>(refused_down),
      static_cast<unsigned long long>(s.sent), static_cast<unsigned long long>(s.confirmed),
      static_cast<unsigned long long>(s.dropped_stale), static_cast<unsigned long long>(s.dropped_partial),
      static_cast<unsigned long long>(s.dropped_bus_down), static_cast<unsigned long long>(s.dropped_queue_full),
      static_cast<unsigned long long>(s.dropped_superseded), static_cast<unsigned long long>(s.failed_write), static_cast<unsigned long long>(s.in_queue),
      static_cast<unsigned long long>(s.write_retries), static_cast<unsigned long long>(s.write_errors),
      static_cast<unsigned long long>(s.confirm_timeouts), static_cast<unsigned long long>(s.confirm_mismatch),
      static_cast<unsigned long long>(s.down_events), static_cast<unsigned long long>(s.reopen_ok),
      static_cast<unsigned long long>(s.reopen_failed), static_cast<unsigned long long>(s.bus_off_events),
      static_cast<unsigned long long>(s.rx_frames), static_cast<unsigned long long>(s.rx_rejected),
      static_cast<unsigned long long>(s.status_received), static_cast<unsigned long long>(s.status_bad),
      static_cast<unsigned long long>(s.node_status_received), static_cast<unsigned long long>(lat.count()),
      static_cast<double>(lat.quantile_ns(0.5)) / 1e3, static_cast<double>(lat.quantile_ns(0.99)) / 1e3,
      static_cast<double>(lat.max_ns()) / 1e3, static_cast<double>(fault_raised_ns) / 1e9,
      static_cast<double>(fault_recovered_ns) / 1e9, worst_silent, accounting_ok ? "true" : "false",
      status_ok ? "true" : "false", fault_ok ? "true" : "false");
  std::fwrite(buf, 1, static_cast<std::size_t>(len), stdout);
  if (!report.empty()) {
    if (FILE* f = std::fopen(report.c_str(), "w")) {
      std::fwrite(buf, 1, static_cast<std::size_t>(len), f);
      std::fclose(f);
    }
  }
  return accounting_ok && status_ok && fault_ok ? 0 : 1;
}
