// The world file: World to and from JSON text (format "irbl-world" version 1), save and load.
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>

#include "irbl/models/world.hpp"

namespace irbl::models {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

using Json = nlohmann::ordered_json;

Json vec(const Vec3& v) { return Json::array({v.x(), v.y(), v.z()}); }

// Typed reads of one JSON object's fields, for from_json. A missing key keeps the caller's default;
// a present one must have the expected type (numbers finite), else the first error is kept, naming
// the field. Nothing here throws (nlohmann's get<T>() would on a mismatch, and its number
// conversions are undefined out of range).
class Fields {
 public:
  Fields(const Json& obj, std::string where, std::string& err) : obj_(obj), where_(std::move(where)), err_(err) {}

  const Json* get(const char* key) const {
    if (!err_.empty() || !obj_.is_object()) return nullptr;
    const auto it = obj_.find(key);
    return it == obj_.end() ? nullptr : &*it;
  }
  bool fail(const char* key, const char* why) {
    if (err_.empty()) err_ = where_ + key + ": " + why;
    return false;
  }
  void number(const char* key, double& v, double lo = -kInf, double hi = kInf) {
    if (const Json* j = get(key)) {
      if (!j->is_number()) return (void)fail(key, "must be a number");
      const double d = j->get<double>();
      if (!std::isfinite(d)) return (void)fail(key, "must be finite");
      if (d < lo || d > hi) return (void)fail(key, "out of range");
      v = d;
    }
  }
  void unsigned_integer(const char* key, std::uint64_t& v) {
    if (const Json* j = get(key)) {
      if (!j->is_number_unsigned()) return (void)fail(key, "must be an integer >= 0");
      v = j->get<std::uint64_t>();
    }
  }
  void boolean(const char* key, bool& v) {
    if (const Json* j = get(key)) {
      if (!j->is_boolean()) return (void)fail(key, "must be true or false");
      v = j->get<bool>();
    }
  }
  void string(const char* key, std::string& v) {
    if (const Json* j = get(key)) {
      if (!j->is_string()) return (void)fail(key, "must be a string");
      v = j->get<std::string>();
    }
  }
  /// An array of `n` finite numbers into out[0..n).
  bool numbers(const char* key, double* out, std::size_t n, bool required) {
    const Json* j = get(key);
    if (j == nullptr) return !required ? err_.empty() : fail(key, "missing");
    if (!j->is_array() || j->size() != n) return fail(key, n == 3 ? "must be [x, y, z]" : "must be a pair of numbers");
    for (std::size_t k = 0; k < n; ++k) {
      if (!(*j)[k].is_number() || !std::isfinite((*j)[k].get<double>())) return fail(key, "must hold finite numbers");
      out[k] = (*j)[k].get<double>();
    }
    return true;
  }
  bool vec3(const char* key, Vec3& v, bool required = false) {
    double d[3];
    if (!numbers(key, d, 3, required)) return false;
    if (get(key) != nullptr) v = Vec3(d[0], d[1], d[2]);
    return true;
  }
  /// The field as an object or an array (nullptr when missing or of another type, the latter an error).
  const Json* object(const char* key) { return typed(key, &Json::is_object, "must be an object"); }
  const Json* array(const char* key) { return typed(key, &Json::is_array, "must be an array"); }

 private:
  const Json* typed(const char* key, bool (Json::*is)() const noexcept, const char* why) {
    const Json* j = get(key);
    if (j != nullptr && !(j->*is)()) {
      fail(key, why);
      return nullptr;
    }
    return j;
  }
  const Json& obj_;
  std::string where_;
  std::string& err_;
};

// Generator parameters are kept as text and dumped again (recursively): bound their nesting.
bool nesting_within(const Json& j, int depth) {
  if (!j.is_structured()) return true;
  if (depth == 0) return false;
  for (const Json& e : j)
    if (!nesting_within(e, depth - 1)) return false;
  return true;
}
constexpr int kMaxParamsDepth = 32;
constexpr double kMaxReflectivity = 255.0;  // Livox scale
}  // namespace

std::string World::to_json() const {
  Json j;
  j["format"] = "irbl-world";
  j["version"] = 1;
  j["generator"] = generator;
  j["seed"] = seed;
  Json params = Json::parse(params_json.empty() ? std::string("{}") : params_json, nullptr, false);
  j["params"] = params.is_discarded() ? Json::object() : params;
  j["ground"] = {{"enabled", ground_enabled_}, {"z", ground_z_}, {"reflectivity", ground_reflectivity}};
  Json t;
  if (std::isfinite(tau.value))
    t["value"] = tau.value;
  else
    t["value"] = nullptr;
  t["delta"] = tau.delta;
  t["trials"] = tau.trials;
  t["seed"] = tau.seed;
  t["cap"] = tau.cap;
  t["region"] = {{"lo", vec(tau.region_lo)}, {"hi", vec(tau.region_hi)}, {"disc_radius", tau.disc_radius}};
  t["method"] = tau.method;
  j["tau"] = t;
  Json robots = Json::array();
  for (const RobotTask& r : tasks_) robots.push_back({{"start", vec(r.start)}, {"goal", vec(r.goal)}});
  j["robots"] = robots;
  Json obs = Json::array();
  for (const Obstacle& ob : obstacles_) {
    Json o;
    switch (ob.kind) {
      case ObstacleKind::kCylinder:
        o["type"] = "cylinder";
        o["center"] = Json::array({ob.p0.x(), ob.p0.y()});
        o["z"] = Json::array({ob.p0.z(), ob.p1.z()});
        o["radius"] = ob.radius;
        break;
      case ObstacleKind::kSphere:
        o["type"] = "sphere";
        o["center"] = vec(ob.p0);
        o["radius"] = ob.radius;
        break;
      case ObstacleKind::kBox:
        o["type"] = "box";
        o["min"] = vec(ob.p0);
        o["max"] = vec(ob.p1);
        break;
    }
    o["reflectivity"] = ob.reflectivity;
    obs.push_back(o);
  }
  j["obstacles"] = obs;
  return j.dump(1);
}

bool World::from_json(const std::string& text, std::string* error) {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  const Json j = Json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return fail("not a JSON object");
  const auto format = j.find("format");
  if (format == j.end() || !format->is_string() || format->get<std::string>() != "irbl-world") {
    return fail("format is not irbl-world");
  }
  const auto version = j.find("version");
  if (version == j.end() || !version->is_number_integer() || version->get<std::int64_t>() != 1) {
    return fail("unsupported version");
  }
  World w;
  std::string err;
  Fields top(j, "", err);
  top.string("generator", w.generator);
  top.unsigned_integer("seed", w.seed);
  if (const Json* p = top.get("params")) {
    if (!nesting_within(*p, kMaxParamsDepth)) return fail("params: nested deeper than 32 levels");
    w.params_json = p->dump();
  }
  if (const Json* g = top.object("ground")) {
    Fields f(*g, "ground.", err);
    bool enabled = true;
    double z = 0.0;
    f.boolean("enabled", enabled);
    f.number("z", z);
    f.number("reflectivity", w.ground_reflectivity, 0.0, kMaxReflectivity);
    w.set_ground(enabled, z);
  }
  if (const Json* t = top.object("tau")) {
    Fields f(*t, "tau.", err);
    const Json* value = f.get("value");
    if (value != nullptr && !value->is_null()) f.number("value", w.tau.value);  // null: not measured
    f.number("delta", w.tau.delta);
    f.unsigned_integer("trials", w.tau.trials);
    f.unsigned_integer("seed", w.tau.seed);
    f.number("cap", w.tau.cap);
    f.string("method", w.tau.method);
    if (const Json* r = f.object("region")) {
      Fields rf(*r, "tau.region.", err);
      rf.vec3("lo", w.tau.region_lo);
      rf.vec3("hi", w.tau.region_hi);
      rf.number("disc_radius", w.tau.disc_radius);
    }
  }
  if (const Json* robots = top.array("robots")) {
    for (std::size_t i = 0; i < robots->size() && err.empty(); ++i) {
      const Json& r = (*robots)[i];
      if (!r.is_object()) return fail("robot without start/goal");
      Fields f(r, "robots[" + std::to_string(i) + "].", err);
      RobotTask task;
      if (!f.vec3("start", task.start, true) || !f.vec3("goal", task.goal, true)) break;
      w.tasks_.push_back(task);
    }
  }
  if (const Json* obstacles = top.array("obstacles")) {
    for (std::size_t i = 0; i < obstacles->size() && err.empty(); ++i) {
      const Json& o = (*obstacles)[i];
      const std::string where = "obstacles[" + std::to_string(i) + "]";
      if (!o.is_object()) return fail(where + ": must be an object");
      Fields f(o, where + ".", err);
      std::string type;
      double refl = 30.0, radius = 0.0;
      f.string("type", type);
      f.number("reflectivity", refl, 0.0, kMaxReflectivity);
      f.number("radius", radius, 0.0);
      if (!err.empty()) break;
      if (type == "cylinder") {
        double c[2], z[2];
        if (f.numbers("center", c, 2, true) && f.numbers("z", z, 2, true))
          w.add(Obstacle::cylinder(c[0], c[1], z[0], z[1], radius, refl));
      } else if (type == "sphere") {
        Vec3 c;
        if (f.vec3("center", c, true)) w.add(Obstacle::sphere(c, radius, refl));
      } else if (type == "box") {
        Vec3 lo, hi;
        if (f.vec3("min", lo, true) && f.vec3("max", hi, true)) w.add(Obstacle::box(lo, hi, refl));
      } else {
        return fail("unknown obstacle type '" + type + "'");
      }
    }
  }
  if (!err.empty()) return fail(err);
  if (!w.build_index(cell_)) {
    return fail("obstacles too large or too far apart to index (more than " + std::to_string(kMaxIndexCells) +
                " grid cells or " + std::to_string(kMaxIndexEntries) + " entries)");
  }
  *this = std::move(w);
  return true;
}

bool World::save(const std::string& path, std::string* error) const {
  std::ofstream f(path);
  if (!f) {
    if (error) *error = "cannot open " + path;
    return false;
  }
  f << to_json() << '\n';
  return static_cast<bool>(f);
}

bool World::load(const std::string& path, std::string* error) {
  std::ifstream f(path);
  if (!f) {
    if (error) *error = "cannot open " + path;
    return false;
  }
  std::stringstream ss;
  ss << f.rdbuf();
  return from_json(ss.str(), error);
}

}  // namespace irbl::models
