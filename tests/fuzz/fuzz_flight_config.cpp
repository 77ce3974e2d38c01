// libFuzzer entry point for the flight configuration loader (TOML, app/common/flight_config):
// what /etc/irbl/flight.toml holds. Invariants: the result is deterministic; an accepted config
// passes validate_flight_config; a refusal is one non-empty line (it names the key or the line).
#include <cstddef>
#include <cstdint>
#include <string>

#include "flight_config.hpp"
#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  irbl::app::FlightConfig cfg;
  const std::string err = irbl::app::parse_flight_config(text, cfg);
  irbl::app::FlightConfig again;
  IRBL_FUZZ_CHECK(irbl::app::parse_flight_config(text, again) == err);
  if (err.empty()) {
    IRBL_FUZZ_CHECK(irbl::app::validate_flight_config(cfg).empty());
    IRBL_FUZZ_CHECK(cfg.esc.motor_count == again.esc.motor_count && cfg.goal == again.goal &&
                    cfg.lidar.host_ip == again.lidar.host_ip &&
                    cfg.failsafe.lidar_silence_ns == again.failsafe.lidar_silence_ns);
  } else {
    IRBL_FUZZ_CHECK(err.find('\n') == std::string::npos);
  }
  return 0;
}
