#pragma once
// Typed outcome of a fixed-capacity container operation. Overflow is a value the caller must look
// at ([[nodiscard]]), never undefined behaviour and never an exception.
#include <cstdint>

namespace irbl {

enum class ContainerStatus : std::uint8_t {
  kOk = 0,
  kFull,        ///< capacity reached: the element was not stored
  kEmpty,       ///< nothing to pop
  kOutOfRange,  ///< index past size()
};

constexpr const char* to_string(ContainerStatus s) {
  switch (s) {
    case ContainerStatus::kOk: return "ok";
    case ContainerStatus::kFull: return "full";
    case ContainerStatus::kEmpty: return "empty";
    case ContainerStatus::kOutOfRange: return "out_of_range";
  }
  return "unknown";
}

}  // namespace irbl
