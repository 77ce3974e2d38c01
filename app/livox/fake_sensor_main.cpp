// irbl-livox-fake-sensor --ip A.B.C.D --pcap FILE [--speed 1] [--stream-now] [--host-ip H] [--duration S]
// A stand-in MID-360 (see fake_sensor.hpp): answers discovery and parameter commands, streams the
// capture once sampling is started (or at once with --stream-now), exits when done or after --duration.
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
  CLI11_PARSE(app, argc, argv);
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
  std::printf("discovery %llu, commands %llu, bad frames %llu, datagrams sent %llu\n",
              static_cast<unsigned long long>(fs.stats().discovery.load()), static_cast<unsigned long long>(fs.stats().commands.load()),
              static_cast<unsigned long long>(fs.stats().bad_frames.load()), static_cast<unsigned long long>(fs.stats().sent.load()));
  return 0;
}
