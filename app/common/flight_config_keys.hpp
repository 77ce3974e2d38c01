#pragma once
// The flight config's keys, one table per TOML section (key, member, range, doc). The reader's
// unknown-key check, the reading, the range checks of validate_flight_config() and the generated
// reference (docs/config-reference.md, irbl-flight --config-reference) all come from it.
#include <string>

#include "flight_config.hpp"

namespace irbl::app {

/// Reads every known section of a parsed config (toml::table, type-erased to keep toml++ out of
/// this header) into `c`. Empty on success, else the first error, naming its key.
std::string read_config_sections(const void* toml_root, FlightConfig& c);
/// The table's ranges over `c` (file or code): empty, or the first key outside its range.
std::string check_config_ranges(const FlightConfig& c);
/// Every section and key with its type, default (a default FlightConfig), range and meaning.
std::string config_reference_markdown();

}  // namespace irbl::app
