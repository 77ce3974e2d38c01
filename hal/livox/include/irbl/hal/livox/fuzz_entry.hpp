#pragma once
// The one entry point the libFuzzer target and the seed-corpus replay test share: runs a
// datagram through every parser of this library (point/IMU decoder + assembler, control frame).
#include <cstddef>
#include <cstdint>

namespace irbl::hal::livox {
/// Returns 0 always (libFuzzer convention); crashes/sanitizer reports are the failure signal.
int fuzz_one_input(const std::uint8_t* data, std::size_t size);
}  // namespace irbl::hal::livox
