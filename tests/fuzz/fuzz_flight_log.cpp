// libFuzzer entry point for the flight log reader (parse_flight_log, what irbl-logconv reads).
// An accepted log holds every whole record after its header, flags a partial last one, and
// written back in the same layout gives the input's bytes up to that partial record. Its CSV (what
// irbl-logconv prints) is written too, to /dev/null.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <span>
#include <vector>

#include "flight_log_reader.hpp"
#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  irbl::app::FlightLog log;
  if (!irbl::app::parse_flight_log(std::span<const std::uint8_t>(data, size), log).empty()) return 0;
  const std::size_t head = 8 + 4 + log.header.size() + 4;
  IRBL_FUZZ_CHECK(head <= size);
  constexpr std::size_t kRecord = sizeof(irbl::hal::LogRecord);
  IRBL_FUZZ_CHECK(log.records.size() == (size - head) / kRecord);
  IRBL_FUZZ_CHECK(log.truncated == ((size - head) % kRecord != 0));

  std::vector<std::uint8_t> out;
  auto put = [&out](const void* p, std::size_t n) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    out.insert(out.end(), b, b + n);
  };
  const auto hlen = static_cast<std::uint32_t>(log.header.size());
  const auto rsize = static_cast<std::uint32_t>(kRecord);
  put("IRBLLOG1", 8);
  put(&hlen, sizeof hlen);
  put(log.header.data(), log.header.size());
  put(&rsize, sizeof rsize);
  for (const irbl::hal::LogRecord& r : log.records) put(&r, kRecord);
  IRBL_FUZZ_CHECK(out.size() <= size && std::memcmp(out.data(), data, out.size()) == 0);
  IRBL_FUZZ_CHECK(size - out.size() < kRecord);
  static std::FILE* const null = std::fopen("/dev/null", "w");
  IRBL_FUZZ_CHECK(null != nullptr);
  irbl::app::write_flight_log_csv(log, null);
  return 0;
}
