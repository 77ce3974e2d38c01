// libFuzzer entry point for the DroneCAN reassembler and the payload decoders behind it. The
// input is a frame sequence, one record per frame: [ctl][id LE 4 bytes][dt ms][data: min(len, 8)
// bytes], where ctl bits 0-3 = len (values > 8 test the length check), bits 4-6 = CanFrame flags.
// Invariants: every frame gets exactly one counted result; a completed transfer is of an accepted
// type and no longer than that type's maximum payload.
#include <cstddef>
#include <cstdint>

#include "fuzz_check.hpp"
#include "irbl/dronecan/messages.hpp"
#include "irbl/dronecan/reassembler.hpp"

using namespace irbl;
using namespace irbl::dronecan;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Reassembler rx{ReassemblerConfig{100'000'000}};
  constexpr std::size_t kRawCommandMaxPayload = 35;  // 20 x 14 bits, tail array optimised
  IRBL_FUZZ_CHECK(rx.accept_type({TransferKind::kMessage, kEscStatusId, kEscStatusSignature, kEscStatusSize}));
  IRBL_FUZZ_CHECK(rx.accept_type({TransferKind::kMessage, kRawCommandId, kRawCommandSignature, kRawCommandMaxPayload}));
  IRBL_FUZZ_CHECK(rx.accept_type({TransferKind::kMessage, kNodeStatusId, kNodeStatusSignature, kNodeStatusSize}));
  std::size_t i = 0;
  std::int64_t t = 0;
  std::uint64_t frames = 0;
  while (i + 6 <= size) {
    hal::CanFrame f;
    const std::uint8_t ctl = data[i];
    f.len = static_cast<std::uint8_t>(ctl & 0x0FU);
    f.flags = static_cast<std::uint8_t>((ctl >> 4) & 0x07U);
    f.id = (static_cast<std::uint32_t>(data[i + 1]) | (static_cast<std::uint32_t>(data[i + 2]) << 8) |
            (static_cast<std::uint32_t>(data[i + 3]) << 16) | (static_cast<std::uint32_t>(data[i + 4]) << 24)) &
           hal::CanFrame::kMaxExtendedId;
    t += static_cast<std::int64_t>(data[i + 5]) * 1'000'000;
    i += 6;
    const std::size_t n = f.len < 8 ? f.len : 8;
    for (std::size_t k = 0; k < n && i < size; ++k) f.data[k] = data[i++];
    f.stamp_ns = t;
    ++frames;
    const RxResult res = rx.accept(f, t);
    IRBL_FUZZ_CHECK(irbl::fuzz::named(to_string(res)));
    if (res != RxResult::kComplete) continue;
    const RxTransfer& tr = rx.transfer();
    IRBL_FUZZ_CHECK(tr.id.kind == TransferKind::kMessage);
    EscStatus s;
    RawCommand r;
    NodeStatus ns;
    switch (tr.id.data_type_id) {
      case kEscStatusId:
        IRBL_FUZZ_CHECK(tr.payload.size() <= kEscStatusSize);
        (void)decode_esc_status(tr.payload, s);
        break;
      case kRawCommandId:
        IRBL_FUZZ_CHECK(tr.payload.size() <= kRawCommandMaxPayload);
        (void)decode_raw_command(tr.payload, r);
        (void)decode_raw_command(tr.payload, r, false);
        break;
      case kNodeStatusId:
        IRBL_FUZZ_CHECK(tr.payload.size() <= kNodeStatusSize);
        (void)decode_node_status(tr.payload, ns);
        break;
      default:
        IRBL_FUZZ_CHECK(false);  // a type never accepted
    }
  }
  std::uint64_t sum = 0;
  for (std::size_t r = 0; r < static_cast<std::size_t>(RxResult::kCount); ++r)
    sum += rx.count(static_cast<RxResult>(r));
  IRBL_FUZZ_CHECK(sum == frames);
  return 0;
}
