#pragma once
// IEEE 754 binary16 (spec: lidar-and-can-protocols.md sec. B, "float16 is IEEE754 binary16"), used
// by uavcan.equipment.esc.Status. Conversion by bit manipulation: round to nearest, ties to even;
// DSDL's saturated cast: a finite value beyond +-65504 gives +-65504, only +-inf gives +-inf;
// NaN stays NaN (quiet).
#include <cstdint>

namespace irbl::dronecan {

[[nodiscard]] std::uint16_t float_to_half(float f);
[[nodiscard]] float half_to_float(std::uint16_t h);

}  // namespace irbl::dronecan
