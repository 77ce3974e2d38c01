#include "irbl/hal/livox/fuzz_entry.hpp"

#include <memory>
#include <span>

#include "irbl/hal/livox/control_frame.hpp"
#include "irbl/hal/livox/frame_assembler.hpp"
#include "irbl/hal/livox/packet_parser.hpp"

namespace irbl::hal::livox {

namespace {
// Long-lived state, as in a receiver: the decoder's sequence tracking and the assembler's window
// see inputs one after another. Made on first use (init), never after.
struct FuzzState {
  PacketDecoder decoder{CrcMode::kAllowZero};
  GyroDeskew deskew;
  FrameAssembler assembler{100'000'000, &deskew};
  ParsedPacket pkt;
};
FuzzState& state() {
  static const std::unique_ptr<FuzzState> s = std::make_unique<FuzzState>();
  return *s;
}
}  // namespace

int fuzz_one_input(const std::uint8_t* data, std::size_t size) {
  FuzzState& s = state();
  const std::span<const std::uint8_t> in(data, size);
  // All three CRC modes on the pure parser, then the stateful path.
  for (const CrcMode m : {CrcMode::kRequire, CrcMode::kAllowZero, CrcMode::kIgnore}) (void)parse_packet(in, m, s.pkt);
  if (s.decoder.decode(in, s.pkt) == ParseStatus::kOk) {
    s.assembler.add_packet(s.pkt);
    if (const hal::LidarFrame* f = s.assembler.acquire_frame()) s.assembler.release_frame(f);
  }
  CommandFrame cmd;
  (void)parse_command(in, cmd);
  return 0;
}

}  // namespace irbl::hal::livox
