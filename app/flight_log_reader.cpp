#include "flight_log_reader.hpp"

#include <cinttypes>
#include <cstring>
#include <fstream>
#include <iterator>
#include <utility>

namespace irbl::app {

namespace {
constexpr char kMagic[8] = {'I', 'R', 'B', 'L', 'L', 'O', 'G', '1'};

// Reads a host-order u32 at `at`; false when the bytes end first.
bool read_u32(std::span<const std::uint8_t> b, std::size_t at, std::uint32_t& v) {
  if (b.size() < at || b.size() - at < sizeof v) return false;
  std::memcpy(&v, b.data() + at, sizeof v);
  return true;
}
}  // namespace

std::string parse_flight_log(std::span<const std::uint8_t> b, FlightLog& out) {
  if (b.size() < sizeof kMagic || std::memcmp(b.data(), kMagic, sizeof kMagic) != 0) {
    return "not an iRBL flight log (bad magic)";
  }
  std::size_t at = sizeof kMagic;
  std::uint32_t hlen = 0;
  if (!read_u32(b, at, hlen) || hlen > kMaxFlightLogHeader) return "bad header length";
  at += sizeof hlen;
  if (b.size() - at < hlen) return "truncated header";
  FlightLog log;
  log.header.assign(reinterpret_cast<const char*>(b.data() + at), hlen);
  at += hlen;
  std::uint32_t rsize = 0;
  if (!read_u32(b, at, rsize)) return "truncated header";
  at += sizeof rsize;
  if (rsize != sizeof(hal::LogRecord)) {
    return "record size " + std::to_string(rsize) + " does not match this build (" +
           std::to_string(sizeof(hal::LogRecord)) + ")";
  }
  const std::size_t n = (b.size() - at) / sizeof(hal::LogRecord);
  log.records.resize(n);
  if (n > 0) std::memcpy(log.records.data(), b.data() + at, n * sizeof(hal::LogRecord));
  log.truncated = (b.size() - at) % sizeof(hal::LogRecord) != 0;
  out = std::move(log);
  return {};
}

std::string read_flight_log(const std::string& path, FlightLog& out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return path + ": cannot open";
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (f.bad()) return path + ": read error";
  std::string e = parse_flight_log(bytes, out);
  return e.empty() ? e : path + ": " + e;
}

void write_flight_log_csv(const FlightLog& log, std::FILE* out) {
  std::fputs("stamp_ns,kind,robot,seq", out);
  for (int i = 0; i < 12; ++i) std::fprintf(out, ",v%d", i);
  std::fputc('\n', out);
  for (const hal::LogRecord& r : log.records) {
    std::fprintf(out, "%" PRId64 ",%u,%u,%u", r.stamp_ns, r.kind, r.robot, r.seq);
    for (double v : r.values) std::fprintf(out, ",%.9g", v);
    std::fputc('\n', out);
  }
}

}  // namespace irbl::app
