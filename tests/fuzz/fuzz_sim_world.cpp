// libFuzzer entry point for the simulator world reader (World::from_json, what irbl-sim --world
// and irbl-flight --hal sim --world load). Invariants:
//  - a refused file leaves the world as it was and says why;
//  - an accepted world is indexed, answers ray and distance queries, and its JSON is a fixed point
//    (to_json, read back, to_json again: the same text; doubles round-trip exactly).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"
#include "irbl/models/world.hpp"

namespace models = irbl::models;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  models::World w;
  const std::string empty = w.to_json();
  std::string error;
  if (!w.from_json(text, &error)) {
    IRBL_FUZZ_CHECK(!error.empty());
    IRBL_FUZZ_CHECK(w.to_json() == empty);
    return 0;
  }
  IRBL_FUZZ_CHECK(w.indexed());
  (void)w.raycast(irbl::Vec3(0.0, 0.0, 1.5), irbl::Vec3(1.0, 0.0, 0.0), 50.0);
  (void)w.distance(irbl::Vec3(0.0, 0.0, 1.5), 10.0);
  const std::string json = w.to_json();
  models::World back;
  IRBL_FUZZ_CHECK(back.from_json(json, &error));
  IRBL_FUZZ_CHECK(back.to_json() == json);
  IRBL_FUZZ_CHECK(back.obstacles().size() == w.obstacles().size() && back.tasks().size() == w.tasks().size());
  return 0;
}
