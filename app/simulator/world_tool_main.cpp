// irbl-sim-world: generate a scenario world (tuned to a target tau), save it as JSON, print its
// tau record; optionally write straight start->goal trajectories (a plot preview).
//
//   irbl-sim-world --scenario forest --robots 5 --seed 1 [--tau 8.67] [--delta 0.2]
//                  [--density D] --out world.json [--preview-csv traj.csv]
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "irbl/models/world_generators.hpp"
#include "metrics.hpp"

int main(int argc, char** argv) {
  using namespace irbl::models;
  GeneratorParams p;
  std::string out, preview;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : nullptr;
    auto need = [&]() {
      if (!v) {
        std::fprintf(stderr, "missing value for %s\n", a.c_str());
        std::exit(2);
      }
      ++i;
      return std::string(v);
    };
    if (a == "--scenario") {
      if (!parse_scenario(need(), &p.scenario)) {
        std::fprintf(stderr,
                     "unknown scenario (single, crossing, crossing-obstacles, forest, swarm, swarm-forest, swap, "
                     "swap-forest)\n");
        return 2;
      }
    } else if (a == "--robots")
      p.robots = std::stoul(need());
    else if (a == "--seed")
      p.seed = std::stoull(need());
    else if (a == "--tau")
      p.target_tau = std::stod(need());
    else if (a == "--delta")
      p.delta = std::stod(need());
    else if (a == "--density")
      p.density = std::stod(need());
    else if (a == "--out")
      out = need();
    else if (a == "--preview-csv")
      preview = need();
    else {
      std::fprintf(stderr,
                   "usage: %s --scenario S --robots N --seed K [--tau T] [--delta D] [--density D] --out FILE "
                   "[--preview-csv FILE]\n",
                   argv[0]);
      return 2;
    }
  }
  if (out.empty()) {
    std::fprintf(stderr, "--out is required\n");
    return 2;
  }
  GeneratorInfo info;
  const World w = generate_world(p, &info);
  std::string err;
  if (!w.save(out, &err)) {
    std::fprintf(stderr, "%s\n", err.c_str());
    return 1;
  }
  std::printf(
      "%s: %zu obstacles (%zu elements, %.2f per 100 m^2), tau = %.3f m for delta %.2f (n = %llu, seed %llu, cap %.0f "
      "m)\n",
      to_string(p.scenario), w.obstacles().size(), info.elements, info.density, w.tau.value, w.tau.delta,
      static_cast<unsigned long long>(w.tau.trials), static_cast<unsigned long long>(w.tau.seed), w.tau.cap);
  if (!preview.empty()) {
    std::vector<irbl::sim::TrajectoryRow> rows;
    for (std::size_t r = 0; r < w.tasks().size(); ++r) {
      const RobotTask& t = w.tasks()[r];
      const irbl::Vec3 dir = (t.goal - t.start).normalized();
      for (int k = 0; k <= 100; ++k) {
        const double s = k / 100.0;
        const double speed = 2.0 * std::sin(3.14159265358979 * s);  // preview only
        rows.push_back({static_cast<std::uint32_t>(r), 35.0 * s, t.start + s * (t.goal - t.start), speed * dir});
      }
    }
    if (!irbl::sim::write_text_file(preview, irbl::sim::trajectories_csv(rows), &err)) {
      std::fprintf(stderr, "%s\n", err.c_str());
      return 1;
    }
  }
  return 0;
}
