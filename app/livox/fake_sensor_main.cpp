// irbl-livox-fake-sensor --ip A.B.C.D --pcap FILE [--speed 1] [--stream-now] [--host-ip H] [--duration S]
//                        [--sn SERIAL] [--push-period-ms 1000] [--boot-delay S]
// A stand-in MID-360 (see fake_sensor.hpp): answers discovery, parameter configuration and queries,
// pushes its state, streams the capture while sampling (or at once with --stream-now) in the
// configured point data type, exits when done or after --duration.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>

#include "fake_sensor.hpp"
#include "irbl/hal/replay/udp_frame.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Fake Livox MID-360: control answers + capture streaming"};
  std::string ip = "0.0.0.0", host = "127.0.0.1";
  double duration = 0;
  irbl::app::FakeSensorConfig cfg;
  app.add_option("--ip", ip, "sensor address to bind");
  app.add_option("--pcap", cfg.pcap, "capture to stream");
  app.add_option("--speed", cfg.speed, "1 = capture timing, 0 = as fast as possible");
  app.add_option("--host-ip", host, "where to stream before a host IP is configured");
  app.add_option("--duration", duration, "exit after this many seconds (0 = when the stream is done)");
  app.add_flag("--stream-now", cfg.stream_immediately, "stream without waiting for the start command");
  app.add_option("--sn", cfg.sn, "serial number in the discovery ACK and key 0x8000 (15 characters at most)");
  app.add_option("--push-period-ms", cfg.push_period_ms, "0x0102 push period (0 = no pushes)");
  double boot_delay_s = 0;
  app.add_option("--boot-delay", boot_delay_s, "answer nothing for this many seconds after start, as a booting MID-360");
  CLI11_PARSE(app, argc, argv);
  cfg.boot_delay_ms = static_cast<int>(boot_delay_s * 1000);
  if (!irbl::hal::replay::parse_ipv4(ip.c_str(), cfg.ip) || !irbl::hal::replay::parse_ipv4(host.c_str(), cfg.host_ip)) {
    std::fprintf(stderr, "irbl-livox-fake-sensor: bad IPv4 address\n");
    return 1;
  }
  irbl::app::FakeSensor fs;
  std::string err;
  if (!fs.open(cfg, &err)) {
    std::fprintf(stderr, "irbl-livox-fake-sensor: %s\n", err.c_str());
    return 1;
  }
  fs.start();
  for (int ms = 0; duration <= 0 || ms < static_cast<int>(duration * 1000); ms += 10) {
    if (!cfg.pcap.empty() && duration <= 0 && fs.stats().done_streaming) break;
    ::usleep(10000);
  }
  fs.stop();
  const auto& st = fs.stats();
  std::printf("discovery %llu, commands %llu, queries %llu, pushes %llu, bad frames %llu, datagrams sent %llu\n",
              static_cast<unsigned long long>(st.discovery.load()), static_cast<unsigned long long>(st.commands.load()),
              static_cast<unsigned long long>(st.queries.load()), static_cast<unsigned long long>(st.pushes.load()),
              static_cast<unsigned long long>(st.bad_frames.load()), static_cast<unsigned long long>(st.sent.load()));
  return 0;
}
