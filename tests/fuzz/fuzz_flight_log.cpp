// libFuzzer entry point for the flight log reader (parse_flight_log, what irbl-logconv reads).
// An accepted log accounts for every byte after its header (whole good frames, skipped damaged
// bytes, a torn tail shorter than a frame), its gaps agree with the sequence numbers it returns,
// and an undamaged one written back frame by frame gives the input's bytes up to the torn tail.
// Its CSV (what irbl-logconv prints) is written too, to /dev/null.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <span>
#include <string>

#include "flight_log_reader.hpp"
#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  irbl::app::FlightLog log;
  if (!irbl::app::parse_flight_log(std::span<const std::uint8_t>(data, size), log).ok()) return 0;
  const std::string head = irbl::hal::encode_flight_log_header(log.header);
  IRBL_FUZZ_CHECK(head.size() <= size && std::memcmp(head.data(), data, head.size()) == 0);
  constexpr std::size_t kFrame = sizeof(irbl::hal::LogFrame);
  const irbl::app::FlightLogDamage& d = log.damage;
  IRBL_FUZZ_CHECK(d.torn_tail_bytes < kFrame);
  IRBL_FUZZ_CHECK(log.records.size() * kFrame + d.skipped_bytes + d.torn_tail_bytes == size - head.size());
  IRBL_FUZZ_CHECK((d.corrupt_spans == 0) == (d.skipped_bytes == 0));
  IRBL_FUZZ_CHECK(d.corrupt_frames * kFrame >= d.skipped_bytes - d.skipped_bytes % kFrame);

  // Gaps and order, recomputed from the returned sequence numbers.
  std::uint64_t missing = 0, out_of_order = 0, gaps = 0;
  for (std::size_t i = 0; i < log.records.size(); ++i) {
    const std::uint64_t s = log.records[i].seq;
    const std::uint64_t expect = i == 0 ? 0 : log.records[i - 1].seq + 1;
    if (i > 0 && s <= log.records[i - 1].seq) {
      ++out_of_order;
    } else if (s > expect) {
      ++gaps;
      missing += s - expect;
    }
  }
  IRBL_FUZZ_CHECK(missing == d.missing_frames && gaps == d.gaps.size() && out_of_order == d.out_of_order);

  if (d.corrupt_spans == 0) {
    std::size_t at = head.size();
    for (const irbl::app::FlightLogEntry& e : log.records) {
      const irbl::hal::LogFrame f = irbl::hal::make_log_frame(e.seq, e.record);
      IRBL_FUZZ_CHECK(std::memcmp(&f, data + at, kFrame) == 0);
      at += kFrame;
    }
    IRBL_FUZZ_CHECK(size - at == d.torn_tail_bytes);
  }
  static std::FILE* const null = std::fopen("/dev/null", "w");
  IRBL_FUZZ_CHECK(null != nullptr);
  irbl::app::write_flight_log_csv(log, null);
  (void)irbl::app::describe_flight_log(log);
  return 0;
}
