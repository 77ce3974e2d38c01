// irbl-livox-listen: runs the live MID-360 receiver (hal/linux LivoxReceiver) until the stream
// goes quiet, then reports what arrived as JSON: datagrams, points, checksum (as in the capture
// ground truth), every counter, and the receive path's CPU time (getrusage of this process, so
// the share of one core over the streaming interval). With --truth, exits 0 only when every
// point of the ground truth arrived unchanged, 2 otherwise (the loss is in the report).
//   irbl-livox-listen --host-ip 192.168.1.5 --sensor-ip 192.168.1.12 [--truth T.json] [--idle 1.0]
//                     [--timeout 30] [--report FILE] [--control [--discovery-timeout 10] [--interface IF]]
//                     [--ready-file FILE]
#include <sys/resource.h>
#include <time.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "irbl/hal/linux/livox_control_client.hpp"
#include "irbl/hal/linux/livox_receiver.hpp"
#include "irbl/hal/linux/monotonic_clock.hpp"
#include "irbl/hal/livox/point_checksum.hpp"
#include "irbl/hal/replay/udp_frame.hpp"

using namespace irbl;

namespace {
double cpu_seconds() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Receive a Livox MID-360 stream and report points, checksum, counters and CPU use"};
  std::string host = "0.0.0.0", sensor = "0.0.0.0", truth_path, report_path, ready_file;
  double idle_s = 1.0, timeout_s = 30.0;
  bool control = false;
  double batch_ms = 5.0;
  hal::linux_backend::LivoxReceiverConfig rc;
  app.add_option("--host-ip", host, "bind address");
  app.add_option("--sensor-ip", sensor, "accept only this source (0.0.0.0 = any)");
  app.add_option("--point-port", rc.point_port);
  app.add_option("--imu-port", rc.imu_port);
  app.add_option("--sensor-point-port", rc.sensor_point_port, "accept points only from this source port (0 = any)");
  app.add_option("--sensor-imu-port", rc.sensor_imu_port, "accept IMU only from this source port (0 = any)");
  app.add_option("--truth", truth_path, "ground truth JSON of the capture being sent");
  app.add_option("--idle", idle_s, "stop this long after the last datagram (s)");
  app.add_option("--timeout", timeout_s, "give up when nothing arrives for this long (s)");
  app.add_option("--report", report_path, "write the JSON report here too");
  app.add_option("--ready-file", ready_file, "touch this file once the sockets are bound");
  app.add_option("--batch-ms", batch_ms, "wake every this many ms and drain (0 = wake per datagram)");
  app.add_flag("--control", control, "discover the sensor, set host IP/ports, start sampling first");
  double discovery_timeout_s = 10.0;
  std::string interface;
  app.add_option("--discovery-timeout", discovery_timeout_s, "with --control: give up discovery after this long (s)");
  app.add_option("--interface", interface, "with --control: bind the control sockets to this interface too");
  CLI11_PARSE(app, argc, argv);
  if (!hal::replay::parse_ipv4(host.c_str(), rc.host_ip) || !hal::replay::parse_ipv4(sensor.c_str(), rc.sensor_ip)) {
    std::fprintf(stderr, "irbl-livox-listen: bad IPv4 address\n");
    return 1;
  }
  hal::linux_backend::MonotonicClock clock;
  hal::linux_backend::LivoxReceiver rx;
  std::string err;
  if (!rx.open(rc, clock, &err)) {
    std::fprintf(stderr, "irbl-livox-listen: %s\n", err.c_str());
    return 1;
  }
  int discovery_ms = -1, discovery_requests = 0;
  if (control) {
    hal::linux_backend::LivoxControlClient cc;
    hal::linux_backend::DiscoveredSensor found;
    hal::linux_backend::ControlError e = cc.open(rc.host_ip, {}, &err, interface);
    // As SDK2: broadcast every second until the sensor (or, without --sensor-ip, any) answers.
    if (e == hal::linux_backend::ControlError::kOk)
      e = cc.discover(0xFFFFFFFFu, static_cast<int>(discovery_timeout_s * 1000), found, &err, rc.sensor_ip);
    discovery_ms = found.waited_ms;
    discovery_requests = found.requests;
    if (e == hal::linux_backend::ControlError::kOk)
      std::fprintf(stderr, "irbl-livox-listen: sensor %u.%u.%u.%u (sn %s) answered discovery after %d ms, %d requests\n",
                   found.ip >> 24, (found.ip >> 16) & 0xFF, (found.ip >> 8) & 0xFF, found.ip & 0xFF, found.sn.c_str(),
                   found.waited_ms, found.requests);
    // The sensor sends from the source ports the receiver accepts (A1 when those are "any").
    const auto src_point = rc.sensor_point_port != 0 ? rc.sensor_point_port : hal::livox::kLidarPointPort;
    const auto src_imu = rc.sensor_imu_port != 0 ? rc.sensor_imu_port : hal::livox::kLidarImuPort;
    if (e == hal::linux_backend::ControlError::kOk)
      e = cc.set_host(found.ip, rc.host_ip, rc.point_port, rc.imu_port, 1000, &err, src_point, src_imu);
    if (e == hal::linux_backend::ControlError::kOk) e = cc.start_sampling(found.ip, 1000, &err);
    if (e != hal::linux_backend::ControlError::kOk) {
      std::fprintf(stderr, "irbl-livox-listen: control: %s: %s\n", hal::linux_backend::to_string(e), err.c_str());
      return 1;
    }
  }
  if (!ready_file.empty()) std::ofstream(ready_file) << "ready\n";

  hal::livox::PointChecksum got;
  std::uint64_t frames = 0, imu = 0;
  auto drain = [&]() {
    while (const hal::LidarFrame* f = rx.acquire_next_frame()) {
      ++frames;
      for (std::uint32_t i = 0; i < f->count; ++i) got.add_metres(f->points[i].x, f->points[i].y, f->points[i].z);
      rx.release_frame(f);
    }
    hal::ImuSample s;
    while (rx.poll(s)) ++imu;
  };
  // The receive loop runs on this thread: poll_once is the whole receive path, so the process
  // CPU time over the streaming interval is the receive path's cost.
  // CPU time is sampled at the first and the last wake-up that got data: the share of one core
  // over the streaming interval, without the start-up and the idle tail.
  double cpu_first = 0, cpu_last = 0;
  std::uint64_t dgrams_first = 0;
  std::int64_t first_ns = 0, last_ns = clock.now_ns();
  const std::int64_t start_ns = last_ns;
  const auto period_ns = static_cast<std::int64_t>(batch_ms * 1e6);
  timespec next;
  ::clock_gettime(CLOCK_MONOTONIC, &next);
  for (;;) {
    int n = 0;
    if (period_ns > 0) {
      n = rx.drain_all();
      next.tv_nsec += period_ns;
      while (next.tv_nsec >= 1'000'000'000) {
        next.tv_nsec -= 1'000'000'000;
        ++next.tv_sec;
      }
      (void)::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
    } else {
      n = rx.poll_once(20);
    }
    const std::int64_t now = clock.now_ns();
    if (n > 0) {
      if (first_ns == 0) {
        first_ns = now;
        cpu_first = cpu_seconds();
        dgrams_first = rx.counters().datagrams.load();
      } else {
        cpu_last = cpu_seconds();
      }
      last_ns = now;
    }
    drain();
    if (first_ns != 0 && now - last_ns > static_cast<std::int64_t>(idle_s * 1e9)) break;
    if (first_ns == 0 && now - start_ns > static_cast<std::int64_t>(timeout_s * 1e9)) break;
  }
  rx.flush();
  drain();
  const double cpu = cpu_last > cpu_first ? cpu_last - cpu_first : 0.0;
  const double span = first_ns ? static_cast<double>(last_ns - first_ns) * 1e-9 : 0.0;
  const auto dgrams_in_span = static_cast<double>(rx.counters().datagrams.load() - dgrams_first);

  nlohmann::json j;
  j["datagrams"] = rx.counters().datagrams.load();
  j["batches"] = rx.counters().batches.load();
  j["foreign_sensor"] = rx.counters().foreign_sensor.load();
  j["wrong_port"] = rx.counters().wrong_port.load();
  j["truncated"] = rx.counters().truncated.load();
  j["rejected"] = rx.counters().rejected.load();
  j["kernel_dropped"] = rx.counters().kernel_dropped.load();
  j["held_for_room"] = rx.counters().held_for_room.load();
  j["imu_queue_full"] = rx.counters().imu_queue_full.load();
  const auto& bc = rx.burst();
  j["burst"] = {{"rcvbuf_bytes", bc.rcvbuf_bytes}, {"datagrams", bc.datagrams},
                {"datagrams_per_window", bc.datagrams_per_window}, {"frames", bc.frames}, {"pool", bc.pool}};
  j["frames"] = frames;
  j["imu_samples"] = imu;
  j["points"] = got.count;
  j["sum_x_mm"] = got.sum_x_mm;
  j["sum_y_mm"] = got.sum_y_mm;
  j["sum_z_mm"] = got.sum_z_mm;
  const auto& d = rx.decoder();
  j["parser"] = {{"accepted", d.accepted}, {"points", d.points}, {"bad_length", d.bad_length}, {"bad_version", d.bad_version}, {"bad_crc", d.bad_crc},
                 {"bad_timestamp", d.bad_timestamp}, {"zero_crc", d.zero_crc},
                 {"unknown_type", d.unknown_type}, {"bad_dot_num", d.bad_dot_num}, {"out_of_order", d.out_of_order},
                 {"gaps", d.gaps}, {"lost_packets", d.lost_packets}};
  const auto& a = rx.assembler();
  j["assembler"] = {{"frames", a.frames_published}, {"frames_no_buffer", a.frames_no_buffer},
                    {"points_late", a.points_late}, {"points_no_buffer", a.points_no_buffer},
                    {"points_frame_full", a.points_frame_full}, {"points_no_return", a.points_no_return}};
  j["stream_seconds"] = span;
  j["cpu_seconds"] = cpu;
  j["cpu_share_of_one_core"] = span > 0 ? cpu / span : 0.0;
  j["datagrams_per_second"] = span > 0 ? dgrams_in_span / span : 0.0;
  // Scaled to the MID-360's own packet rate (200,000 pts/s / 96 = 2,083 point + 200 IMU packets/s,
  // fact sheet A4 "Derived"), in case the sender ran slower than the capture's timing.
  j["cpu_share_at_sensor_rate"] = dgrams_in_span > 0 ? cpu / dgrams_in_span * (200000.0 / 96.0 + 200.0) : 0.0;
  j["batch_ms"] = batch_ms;
  if (control) {
    j["discovery_ms"] = discovery_ms;
    j["discovery_requests"] = discovery_requests;
  }
  int rc_exit = first_ns == 0 ? 3 : 0;
  if (!truth_path.empty()) {
    std::ifstream in(truth_path);
    const nlohmann::json t = nlohmann::json::parse(in, nullptr, false);
    if (t.is_discarded()) {
      std::fprintf(stderr, "irbl-livox-listen: cannot read %s\n", truth_path.c_str());
      return 1;
    }
    const bool ok = got.count == t["points"].get<std::uint64_t>() && got.sum_x_mm == t["sum_x_mm"].get<std::int64_t>() &&
                    got.sum_y_mm == t["sum_y_mm"].get<std::int64_t>() && got.sum_z_mm == t["sum_z_mm"].get<std::int64_t>();
    j["truth_points"] = t["points"];
    j["lost_points"] = static_cast<std::int64_t>(t["points"].get<std::uint64_t>()) - static_cast<std::int64_t>(got.count);
    j["matches_truth"] = ok;
    if (!ok) rc_exit = 2;
  }
  const std::string text = j.dump(1);
  std::printf("%s\n", text.c_str());
  if (!report_path.empty()) std::ofstream(report_path) << text << "\n";
  return rc_exit;
}
