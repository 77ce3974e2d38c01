#pragma once
// The pipeline's tunables by name, as one table (PX4's parameter list, ArduPilot's AP_Param):
// "cell.d_u", "waypoint.lookahead", "mpc.q_v", ... Each entry knows its type, its range and what it
// means, so the simulator's `--set KEY=VALUE`, the ablation harness and `irbl-sim params` all read
// the same list, and a typo or an out-of-range value is an error that names the key. The names of
// the [cell] section are those of the flight config file (flight_config.hpp).
//
// Setting a value does not validate the whole configuration: RobotPipeline's constructor does
// (configure_error()), as for a config file.
#include <span>
#include <string>
#include <string_view>

#include "irbl/pipeline/robot_pipeline.hpp"

namespace irbl::app {

enum class ParameterType : unsigned char { kReal, kCount, kFlag };

struct ParameterInfo {
  const char* name;  ///< "section.key"
  ParameterType type;
  double min;        ///< inclusive range (kFlag: 0..1)
  double max;
  const char* doc;   ///< one line: what it is, unit
};

/// Every parameter, in a stable order (sections grouped).
[[nodiscard]] std::span<const ParameterInfo> pipeline_parameters();

/// Sets `name` in `cfg` from its text ("0.5", "12", "true"/"false"/"1"/"0"). Returns "" on
/// success, else one line naming the key: unknown key, unparsable value, or out of range.
[[nodiscard]] std::string set_pipeline_parameter(pipeline::PipelineConfig& cfg, std::string_view name,
                                                 std::string_view value);

/// Same, from "name=value".
[[nodiscard]] std::string set_pipeline_parameter(pipeline::PipelineConfig& cfg, std::string_view assignment);

/// The value of `name` in `cfg` as text (shortest round-trip form), "" for an unknown name.
[[nodiscard]] std::string get_pipeline_parameter(const pipeline::PipelineConfig& cfg, std::string_view name);

}  // namespace irbl::app
