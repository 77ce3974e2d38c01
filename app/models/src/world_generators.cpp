#include "irbl/models/world_generators.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <numeric>
#include <vector>

#include "irbl/models/sim_rng.hpp"

namespace irbl::models {

const char* to_string(Scenario s) {
  switch (s) {
    case Scenario::kSingle:
      return "single";
    case Scenario::kCrossing:
      return "crossing";
    case Scenario::kCrossingObstacles:
      return "crossing-obstacles";
    case Scenario::kForest:
      return "forest";
    case Scenario::kSwarm:
      return "swarm";
    case Scenario::kSwarmForest:
      return "swarm-forest";
    case Scenario::kSwap:
      return "swap";
    case Scenario::kSwapForest:
      return "swap-forest";
  }
  return "unknown";
}

bool parse_scenario(std::string_view name, Scenario* out) {
  for (Scenario s : {Scenario::kSingle, Scenario::kCrossing, Scenario::kCrossingObstacles, Scenario::kForest,
                     Scenario::kSwarm, Scenario::kSwarmForest, Scenario::kSwap, Scenario::kSwapForest}) {
    if (name == to_string(s)) {
      *out = s;
      return true;
    }
  }
  return false;
}

namespace {

constexpr double kPi = std::numbers::pi;

bool has_obstacles(Scenario s) { return s != Scenario::kCrossing && s != Scenario::kSwarm && s != Scenario::kSwap; }
bool is_scale(Scenario s) {
  return s == Scenario::kSwarm || s == Scenario::kSwarmForest || s == Scenario::kSwap || s == Scenario::kSwapForest;
}

struct Field {
  Vec3 lo, hi;        // placement box (x, y); z = flight band for tau
  bool disc = false;  // crossing-obstacles, swarm: only inside the disc of radius `disc_r`
  double disc_r = 0.0;
  double area() const { return disc ? kPi * disc_r * disc_r : (hi.x() - lo.x()) * (hi.y() - lo.y()); }
};

Field field_of(const GeneratorParams& p) {
  Field f;
  const double z0 = p.flight_z - 0.5;
  const double z1 = p.flight_z + 0.5;
  switch (p.scenario) {
    case Scenario::kSingle:
      f.lo = Vec3(-14.0, -12.0, z0);
      f.hi = Vec3(14.0, 12.0, z1);
      break;
    case Scenario::kCrossing:
    case Scenario::kCrossingObstacles:
      f.lo = Vec3(-9.0, -9.0, z0);
      f.hi = Vec3(9.0, 9.0, z1);
      f.disc = true;
      f.disc_r = 9.0;
      break;
    case Scenario::kForest: {
      // The forest ends 2.5 m short of the starts and goals (15 m at the paper's 35 m path).
      const double hx = std::max(1.0, 0.5 * p.path_length - 2.5);
      f.lo = Vec3(-hx, -15.0, z0);
      f.hi = Vec3(hx, 15.0, z1);
      break;
    }
    case Scenario::kSwarm:
    case Scenario::kSwarmForest: {
      const double r = swarm_radius(p.robots, p.scale_spacing);
      f.lo = Vec3(-r, -r, z0);
      f.hi = Vec3(r, r, z1);
      f.disc = true;
      f.disc_r = r;
      break;
    }
    case Scenario::kSwap:
    case Scenario::kSwapForest: {
      // Every robot's spacing x spacing cell: with one row the robots' segment alone has no area.
      const SwapGrid g = swap_grid(p.robots, p.scale_spacing);
      const double hx = 0.5 * static_cast<double>(g.columns) * g.spacing;
      const double hy = 0.5 * static_cast<double>(g.rows) * g.spacing;
      f.lo = Vec3(-hx, -hy, z0);
      f.hi = Vec3(hx, hy, z1);
      break;
    }
  }
  return f;
}

std::vector<RobotTask> tasks_of(const GeneratorParams& p) {
  std::vector<RobotTask> t;
  const std::size_t n = std::max<std::size_t>(p.robots, 1);
  if (p.scenario == Scenario::kSwarm || p.scenario == Scenario::kSwarmForest) {
    return swarm_tasks(n, p.flight_z, p.scale_spacing);
  }
  if (p.scenario == Scenario::kSwap || p.scenario == Scenario::kSwapForest) {
    return swap_tasks(n, p.flight_z, p.seed, p.scale_spacing);
  }
  if (p.scenario == Scenario::kCrossing || p.scenario == Scenario::kCrossingObstacles) {
    for (std::size_t i = 0; i < n; ++i) {
      const double a = 2.0 * kPi * static_cast<double>(i) / static_cast<double>(n);
      const Vec3 s(p.circle_radius * std::cos(a), p.circle_radius * std::sin(a), p.flight_z);
      t.push_back({s, Vec3(-s.x(), -s.y(), p.flight_z)});
    }
  } else {
    const double half = 0.5 * p.path_length;
    for (std::size_t i = 0; i < n; ++i) {
      const double y = (static_cast<double>(i) - 0.5 * static_cast<double>(n - 1)) * p.robot_spacing;
      t.push_back({Vec3(-half, y, p.flight_z), Vec3(half, y, p.flight_z)});
    }
  }
  return t;
}

// One element (tree, pole or wall) as primitives, with its x-y reach for the clearance test.
struct Element {
  Obstacle parts[12];
  int count = 0;
  Vec3 centre = Vec3::Zero();
  double reach = 0.0;  // x-y radius (from centre) of everything that can be near flight height
  void add(const Obstacle& o) {
    if (count < 12) parts[count++] = o;
  }
};

Element make_tree(SimRng& rng, double x, double y, bool branches, bool canopy) {
  Element e;
  e.centre = Vec3(x, y, 0.0);
  const double r = rng.uniform(0.12, 0.35);
  const double h = rng.uniform(7.0, 10.0);
  e.add(Obstacle::cylinder(x, y, 0.0, h, r, rng.uniform(20.0, 60.0)));
  e.reach = r;
  if (branches) {
    const int nb = static_cast<int>(rng.uniform(0.0, 3.0));  // 0..2 branches, each a chain of spheres
    for (int b = 0; b < nb; ++b) {
      const double a = rng.uniform(0.0, 2.0 * kPi);
      const double zb = rng.uniform(0.8, 4.0);
      const double len = rng.uniform(0.5, 1.2);
      const double rb = rng.uniform(0.07, 0.12);
      for (int k = 1; k <= 3; ++k) {
        const double s = r + len * static_cast<double>(k) / 3.0;
        e.add(Obstacle::sphere(Vec3(x + s * std::cos(a), y + s * std::sin(a), zb + 0.1 * static_cast<double>(k)), rb,
                               rng.uniform(20.0, 60.0)));
      }
      e.reach = std::max(e.reach, r + len + rb);
    }
  }
  if (canopy) {
    const int nc = 2 + static_cast<int>(rng.uniform(0.0, 2.0));
    for (int c = 0; c < nc; ++c) {
      const double a = rng.uniform(0.0, 2.0 * kPi);
      const double off = rng.uniform(0.0, 0.8);
      e.add(Obstacle::sphere(Vec3(x + off * std::cos(a), y + off * std::sin(a), rng.uniform(h - 1.0, h)),
                             rng.uniform(1.0, 1.8), rng.uniform(20.0, 60.0)));
    }
  }
  return e;
}

Element make_pole(SimRng& rng, double x, double y) {
  Element e;
  e.centre = Vec3(x, y, 0.0);
  const double r = rng.uniform(0.2, 0.5);
  e.add(Obstacle::cylinder(x, y, 0.0, rng.uniform(5.0, 8.0), r, rng.uniform(20.0, 60.0)));
  e.reach = r;
  return e;
}

Element make_wall(SimRng& rng, double x, double y) {
  Element e;
  e.centre = Vec3(x, y, 0.0);
  const double len = rng.uniform(1.5, 4.0);
  const double thick = rng.uniform(0.2, 0.4);
  const bool along_x = rng.uniform() < 0.5;
  const double hx = 0.5 * (along_x ? len : thick);
  const double hy = 0.5 * (along_x ? thick : len);
  e.add(Obstacle::box(Vec3(x - hx, y - hy, 0.0), Vec3(x + hx, y + hy, rng.uniform(3.0, 5.0)), rng.uniform(20.0, 60.0)));
  e.reach = std::hypot(hx, hy);
  return e;
}

/// The seeded candidate sequence: element k is the same for every M, so worlds are nested in M.
class Candidates {
 public:
  Candidates(const GeneratorParams& p, const Field& f, const std::vector<RobotTask>& tasks)
      : p_(p), f_(f), tasks_(tasks), rng_(p.seed * 0x9E3779B97F4A7C15ULL + 17) {}

  const Element& get(std::size_t k) {
    while (accepted_.size() <= k && attempts_ < 200000) draw();
    return accepted_[std::min(k, accepted_.size() - 1)];
  }
  bool exhausted(std::size_t k) const { return accepted_.size() <= k && attempts_ >= 200000; }

 private:
  void draw() {
    ++attempts_;
    double x = rng_.uniform(f_.lo.x(), f_.hi.x());
    double y = rng_.uniform(f_.lo.y(), f_.hi.y());
    const double kind = rng_.uniform();
    Element e;
    switch (p_.scenario) {
      case Scenario::kForest:
      case Scenario::kSwarmForest:
      case Scenario::kSwapForest:
        e = make_tree(rng_, x, y, true, true);
        break;
      case Scenario::kSingle:
        e = kind < 0.6 ? make_tree(rng_, x, y, true, false)
                       : (kind < 0.85 ? make_pole(rng_, x, y) : make_wall(rng_, x, y));
        break;
      default:
        e = kind < 0.7 ? make_pole(rng_, x, y)
                       : (kind < 0.85 ? make_tree(rng_, x, y, true, false) : make_wall(rng_, x, y));
        break;
    }
    const bool reflective = rng_.uniform() < p_.reflective_fraction;
    if (f_.disc && std::hypot(x, y) + e.reach > f_.disc_r) return;
    for (const RobotTask& t : tasks_) {
      for (const Vec3& q : {t.start, t.goal})
        if (std::hypot(q.x() - x, q.y() - y) < e.reach + p_.start_clearance + p_.delta) return;
    }
    if (reflective)
      for (int i = 0; i < e.count; ++i) e.parts[i].reflectivity = 200.0;
    accepted_.push_back(e);
  }

  const GeneratorParams& p_;
  const Field& f_;
  const std::vector<RobotTask>& tasks_;
  SimRng rng_;
  std::vector<Element> accepted_;
  std::size_t attempts_ = 0;
};

void fill(World* w, Candidates& c, const std::vector<std::size_t>& chosen) {
  w->clear_obstacles();
  for (const std::size_t k : chosen) {
    if (c.exhausted(k)) break;
    const Element& e = c.get(k);
    for (int i = 0; i < e.count; ++i) w->add(e.parts[i]);
  }
  w->build_index(2.0);
}

std::vector<std::size_t> first(std::size_t m) {
  std::vector<std::size_t> v(m);
  std::iota(v.begin(), v.end(), std::size_t{0});
  return v;
}

constexpr std::size_t kMaxSwapTries = 150;  // tau evaluations of the last-element swap

double default_tau(Scenario s) {
  switch (s) {
    case Scenario::kSingle:
      return 2.036;
    case Scenario::kCrossingObstacles:
      return 6.56;
    case Scenario::kForest:
    case Scenario::kSwarmForest:
    case Scenario::kSwapForest:
      return 8.67;
    case Scenario::kCrossing:
    case Scenario::kSwarm:
    case Scenario::kSwap:
      break;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

TauConfig tau_config_for(const GeneratorParams& p, std::uint64_t trials) {
  const Field f = field_of(p);
  TauConfig c;
  c.delta = p.delta;
  c.trials = trials;
  c.seed = p.seed * 1000003ULL + 7;
  c.cap = p.tau_cap;
  c.region_lo = f.lo;
  c.region_hi = f.hi;
  c.region_disc_radius = f.disc ? f.disc_r : 0.0;
  c.planar = true;
  c.censor_at_region_edge = true;  // tau is the obstacle field's mean free path (traversability_mc.hpp)
  return c;
}

World generate_world(const GeneratorParams& p, GeneratorInfo* info) {
  GeneratorInfo local;
  GeneratorInfo& inf = info ? *info : local;
  inf = GeneratorInfo{};
  World w;
  w.generator = to_string(p.scenario);
  w.seed = p.seed;
  w.set_ground(true, 0.0);
  w.tasks() = tasks_of(p);
  const Field f = field_of(p);
  const double target = std::isnan(p.target_tau) ? default_tau(p.scenario) : p.target_tau;

  std::vector<std::size_t> chosen;  // indices into the candidate sequence
  if (has_obstacles(p.scenario)) {
    Candidates cand(p, f, w.tasks());
    const double per_area = f.area() / 100.0;
    if (!std::isnan(p.density)) {
      chosen = first(static_cast<std::size_t>(std::llround(std::max(0.0, p.density) * per_area)));
    } else {
      // Same Monte Carlo config as the recorded tau (common random numbers): the recorded value is
      // the one the bisection saw.
      const TauConfig tune = tau_config_for(p, p.final_trials);
      auto tau_of_list = [&](const std::vector<std::size_t>& list) {
        fill(&w, cand, list);
        return estimate_traversability(w, tune).tau;
      };
      auto tau_of = [&](std::size_t count) { return tau_of_list(first(count)); };
      // Bracket: grow the count until tau drops below the target.
      std::size_t lo = 0, hi = 16;
      double tau_hi = tau_of(hi);
      while (tau_hi > target && hi < 20000 && !cand.exhausted(hi)) {
        lo = hi;
        hi *= 2;
        tau_hi = tau_of(hi);
        ++inf.iterations;
      }
      // Bisection on the count: tau(lo) > target >= tau(hi).
      while (hi - lo > 1) {
        const std::size_t mid = (lo + hi) / 2;
        const double t = tau_of(mid);
        ++inf.iterations;
        if (t > target)
          lo = mid;
        else
          hi = mid;
        if (std::abs(t - target) <= p.tau_tolerance * target) {
          lo = hi = mid;
          break;
        }
      }
      const double t_lo = tau_of(lo);
      const double t_hi = tau_of(hi);
      chosen = first(std::abs(t_lo - target) < std::abs(t_hi - target) ? lo : hi);
      // One element can close the last wide gap of a small field (crossing-obstacles at delta = 1:
      // 49 elements tau 2.68 m, 50 elements 1.76 m for a 2.21 m target). Then try the first `lo`
      // elements plus one later candidate instead of the `hi`-th, and keep the closest.
      const double tol = p.tau_tolerance * target;
      double best_err = std::min(std::abs(t_lo - target), std::abs(t_hi - target));
      if (best_err > tol && hi == lo + 1) {
        std::vector<std::size_t> trial = first(lo);
        trial.push_back(hi);
        for (std::size_t k = hi + 1, tries = 0; tries < kMaxSwapTries && !cand.exhausted(k); ++k, ++tries) {
          trial.back() = k;
          const double err = std::abs(tau_of_list(trial) - target);
          ++inf.iterations;
          if (err < best_err) {
            best_err = err;
            chosen = trial;
          }
          if (err <= tol) break;
        }
      }
    }
    fill(&w, cand, chosen);
    inf.elements = chosen.size();
    inf.density = static_cast<double>(chosen.size()) / per_area;
  } else {
    w.build_index(2.0);
  }

  const TauConfig fin = tau_config_for(p, p.final_trials);
  if (has_obstacles(p.scenario)) {
    const TauResult r = estimate_traversability(w, fin);
    record_tau(&w, fin, r);
  } else {
    record_tau(&w, fin, TauResult{});  // no obstacles: tau undefined (paper: "-")
    w.tau.trials = 0;
  }

  nlohmann::ordered_json params;
  params["scenario"] = to_string(p.scenario);
  params["robots"] = p.robots;
  params["target_tau"] = std::isnan(target) ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(target);
  params["delta"] = p.delta;
  params["density_per_100m2"] = inf.density;
  params["elements"] = inf.elements;
  params["flight_z"] = p.flight_z;
  params["path_length"] = p.path_length;
  params["circle_radius"] = p.circle_radius;
  params["robot_spacing"] = p.robot_spacing;
  if (is_scale(p.scenario)) params["scale_spacing"] = p.scale_spacing;
  params["start_clearance"] = p.start_clearance;
  params["reflective_fraction"] = p.reflective_fraction;
  w.params_json = params.dump();
  inf.ok = true;
  inf.message = "ok";
  return w;
}

}  // namespace irbl::models
