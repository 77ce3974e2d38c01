// irbl-lidar-synth --world FILE --trajectory FILE --out FILE.pcap [--truth FILE.json]
// A simulated flight as a bit-exact MID-360 capture with its ground truth (see lidar_synth.hpp).
#include <CLI/CLI.hpp>
#include <cstdio>

#include "lidar_synth.hpp"

int main(int argc, char** argv) {
  irbl::app::SynthConfig cfg;
  irbl::app::default_endpoints(cfg);
  CLI::App app{"Synthesise a Livox MID-360 pcap (Ethernet/IPv4/UDP, SDK2 packets) from a simulated flight"};
  app.add_option("--world", cfg.world_path, "world JSON (irbl-sim-world)")->required();
  app.add_option("--trajectory", cfg.trajectory_path, "CSV t,x,y,z,qw,qx,qy,qz")->required();
  app.add_option("--out", cfg.out_path, "output pcap")->required();
  app.add_option("--truth", cfg.truth_path, "ground truth JSON (default OUT.truth.json)");
  app.add_option("--points-per-second", cfg.points_per_second, "ray rate (MID-360: 200000)");
  app.add_option("--imu-rate", cfg.imu_rate_hz, "IMU packets per second");
  app.add_option("--seed", cfg.seed, "LiDAR noise seed");
  app.add_flag("--perfect", cfg.perfect, "no range noise");
  bool no_crc = false;
  app.add_flag("--no-crc", no_crc, "leave crc32 = 0 (firmware that does not fill it)");
  CLI11_PARSE(app, argc, argv);
  cfg.crc = !no_crc;
  irbl::app::SynthResult r;
  std::string err;
  if (!irbl::app::synthesize(cfg, &r, &err)) {
    std::fprintf(stderr, "irbl-lidar-synth: %s\n", err.c_str());
    return 1;
  }
  std::printf("%s: %llu frames, %llu rays, %llu points with a return, %llu point + %llu IMU packets, %.3f s\n",
              cfg.out_path.c_str(), static_cast<unsigned long long>(r.frames), static_cast<unsigned long long>(r.rays),
              static_cast<unsigned long long>(r.truth.count), static_cast<unsigned long long>(r.point_packets),
              static_cast<unsigned long long>(r.imu_packets), static_cast<double>(r.last_record_ns - r.first_record_ns) * 1e-9);
  return 0;
}
