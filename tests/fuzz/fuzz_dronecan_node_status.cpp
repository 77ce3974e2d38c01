// libFuzzer entry point for the uavcan.protocol.NodeStatus decoder (each ESC's health, which the
// preflight and the bus watch). A decoded status has its fields in their DSDL widths, and it
// re-encodes to the input's very 7 bytes (56 bits, no padding: every bit pattern is a message).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "fuzz_check.hpp"
#include "irbl/dronecan/messages.hpp"

namespace dc = irbl::dronecan;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dc::NodeStatus m;
  const dc::CodecError e = dc::decode_node_status(std::span<const std::uint8_t>(data, size), m);
  IRBL_FUZZ_CHECK((e == dc::CodecError::kOk) == (size == dc::kNodeStatusSize));
  IRBL_FUZZ_CHECK(irbl::fuzz::named(dc::to_string(e)));
  if (e != dc::CodecError::kOk) return 0;
  IRBL_FUZZ_CHECK(static_cast<unsigned>(m.health) <= 3 && static_cast<unsigned>(m.mode) <= 7 && m.sub_mode <= 7);

  std::array<std::uint8_t, dc::kNodeStatusSize> out{};
  std::size_t n = 0;
  IRBL_FUZZ_CHECK(dc::encode_node_status(m, out, n) == dc::CodecError::kOk && n == dc::kNodeStatusSize);
  for (std::size_t i = 0; i < dc::kNodeStatusSize; ++i) IRBL_FUZZ_CHECK(out[i] == data[i]);
  return 0;
}
