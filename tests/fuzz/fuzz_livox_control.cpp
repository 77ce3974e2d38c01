// libFuzzer entry point for the MID-360 control frames (fact sheet A2c): what the control client
// reads back from the sensor (discovery and parameter acks). An accepted frame
//  - carries length - 24 data bytes, a view into the input;
//  - re-encodes (encode_command) to a frame that parses to the same fields and data, and to the
//    input's very bytes when its reserved bytes are zero (the encoder writes them as zero).
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "fuzz_check.hpp"
#include "irbl/hal/livox/control_frame.hpp"

namespace lv = irbl::hal::livox;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> in(data, size);
  lv::CommandFrame f;
  const lv::CommandStatus st = lv::parse_command(in, f);
  IRBL_FUZZ_CHECK(irbl::fuzz::named(lv::to_string(st)));
  if (st != lv::CommandStatus::kOk) return 0;
  IRBL_FUZZ_CHECK(size >= lv::kCmdHeaderSize && size <= lv::kCmdMaxLength);
  IRBL_FUZZ_CHECK(f.data.size() == size - lv::kCmdHeaderSize);
  IRBL_FUZZ_CHECK(f.data.empty() || (f.data.data() == data + lv::kCmdHeaderSize));

  std::array<std::uint8_t, lv::kCmdMaxLength> out{};
  const std::size_t len = lv::encode_command(f, out);
  IRBL_FUZZ_CHECK(len == size);
  lv::CommandFrame g;
  IRBL_FUZZ_CHECK(lv::parse_command(std::span<const std::uint8_t>(out.data(), len), g) == lv::CommandStatus::kOk);
  IRBL_FUZZ_CHECK(g.seq == f.seq && g.cmd_id == f.cmd_id && g.cmd_type == f.cmd_type && g.sender == f.sender);
  IRBL_FUZZ_CHECK(std::equal(g.data.begin(), g.data.end(), f.data.begin(), f.data.end()));
  if (std::all_of(data + 12, data + 18, [](std::uint8_t b) { return b == 0; }))
    IRBL_FUZZ_CHECK(std::equal(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(len), data));
  return 0;
}
