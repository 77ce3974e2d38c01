// libFuzzer entry point for the candump log reader (can-utils text, hal/replay/candump): the input
// is a log, one frame per line. A parsed line
//  - has a 1..15 character interface name taken from the line, at most 8 data bytes, an ID within
//    its width, and stamp_ns = stamp_us * 1000;
//  - formats (format_candump_line) to a line that parses to the same record.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_check.hpp"
#include "irbl/hal/replay/candump_log.hpp"

namespace hal = irbl::hal;

namespace {
bool same(const hal::CandumpRecord& a, const hal::CandumpRecord& b) {
  if (a.stamp_us != b.stamp_us || a.iface != b.iface || a.frame.id != b.frame.id || a.frame.flags != b.frame.flags ||
      a.frame.len != b.frame.len || a.frame.stamp_ns != b.frame.stamp_ns)
    return false;
  if (a.frame.remote()) return true;  // a remote frame's data bytes are not on the line
  for (std::size_t i = 0; i < a.frame.len; ++i)
    if (a.frame.data[i] != b.frame.data[i]) return false;
  return true;
}

void check_line(std::string_view line) {
  hal::CandumpRecord r;
  const hal::CandumpError e = hal::parse_candump_line(line, r);
  IRBL_FUZZ_CHECK(irbl::fuzz::named(hal::to_string(e)));
  if (e != hal::CandumpError::kOk) return;
  IRBL_FUZZ_CHECK(!r.iface.empty() && r.iface.size() <= 15);
  IRBL_FUZZ_CHECK(r.iface.data() >= line.data() && r.iface.data() + r.iface.size() <= line.data() + line.size());
  IRBL_FUZZ_CHECK(r.frame.len <= 8 && r.stamp_us >= 0 && r.frame.stamp_ns == r.stamp_us * 1000);
  IRBL_FUZZ_CHECK(r.frame.id <= (r.frame.extended() ? hal::CanFrame::kMaxExtendedId : hal::CanFrame::kMaxStandardId));

  char text[hal::kCandumpMaxLine];
  std::size_t len = 0;
  IRBL_FUZZ_CHECK(hal::format_candump_line(r.stamp_us, r.iface, r.frame, text, len) == hal::CandumpError::kOk);
  IRBL_FUZZ_CHECK(len <= sizeof text && len > 0 && text[len - 1] == '\n');
  hal::CandumpRecord again;
  IRBL_FUZZ_CHECK(hal::parse_candump_line(std::string_view(text, len), again) == hal::CandumpError::kOk);
  IRBL_FUZZ_CHECK(same(r, again));
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view log(reinterpret_cast<const char*>(data), size);
  for (std::size_t start = 0; start <= log.size();) {
    const std::size_t end = log.find('\n', start);
    check_line(log.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start + 1));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return 0;
}
