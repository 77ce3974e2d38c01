// libFuzzer target for the MID-360 parsers: make fuzz (long run) / make fuzz-smoke (bounded).
#include <cstddef>
#include <cstdint>

#include "irbl/hal/livox/fuzz_entry.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return irbl::hal::livox::fuzz_one_input(data, size);
}
