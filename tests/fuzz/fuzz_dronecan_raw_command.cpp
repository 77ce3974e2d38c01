// libFuzzer entry point for the uavcan.equipment.esc.RawCommand decoder (the ESCs' command, which
// the flight side also reads back from the bus), both encodings: tail array optimised (classic CAN,
// the count from the payload length) and with the 5-bit length field (CAN FD). A decoded command
//  - holds at most 20 commands, each in the int14 range, and no more than the bytes carry;
//  - re-encodes (in the same encoding) to a payload that decodes to the same command: the input's
//    bytes up to their zero padding.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "fuzz_check.hpp"
#include "irbl/dronecan/messages.hpp"

namespace dc = irbl::dronecan;

namespace {
void check(std::span<const std::uint8_t> in, bool tao) {
  dc::RawCommand m;
  const dc::CodecError e = dc::decode_raw_command(in, m, tao);
  IRBL_FUZZ_CHECK(irbl::fuzz::named(dc::to_string(e)));
  if (e != dc::CodecError::kOk) return;
  IRBL_FUZZ_CHECK(m.count <= dc::kRawCommandMaxCmds);
  const std::size_t bits = (tao ? 0 : dc::kRawCommandLengthBits) + dc::kRawCommandBits * m.count;
  IRBL_FUZZ_CHECK(bits <= in.size() * 8);
  for (std::size_t i = 0; i < m.count; ++i)
    IRBL_FUZZ_CHECK(m.cmd[i] >= dc::kRawCommandMin && m.cmd[i] <= dc::kRawCommandMax);

  std::array<std::uint8_t, dc::kRawCommandMaxSize> out{};
  std::size_t size = 0;
  IRBL_FUZZ_CHECK(dc::encode_raw_command(m, out, size, tao) == dc::CodecError::kOk);
  IRBL_FUZZ_CHECK(size == (bits + 7) / 8 && size <= in.size());
  dc::RawCommand again;
  IRBL_FUZZ_CHECK(dc::decode_raw_command(std::span(out.data(), size), again, tao) == dc::CodecError::kOk);
  IRBL_FUZZ_CHECK(again.count == m.count && again.cmd == m.cmd);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> in(data, size);
  check(in, true);
  check(in, false);
  return 0;
}
