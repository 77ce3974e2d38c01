#include "flight_log_reader.hpp"

#include <cinttypes>
#include <cstring>
#include <memory>

namespace irbl::app {

std::string read_flight_log(const std::string& path, FlightLog& out) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) return path + ": cannot open";
  char magic[8];
  if (std::fread(magic, 1, 8, f.get()) != 8 || std::memcmp(magic, "IRBLLOG1", 8) != 0) {
    return path + ": not an iRBL flight log (bad magic)";
  }
  std::uint32_t hlen = 0;
  if (std::fread(&hlen, sizeof(hlen), 1, f.get()) != 1 || hlen > (1u << 20)) return path + ": bad header length";
  out.header.resize(hlen);
  if (hlen && std::fread(out.header.data(), 1, hlen, f.get()) != hlen) return path + ": truncated header";
  std::uint32_t rsize = 0;
  if (std::fread(&rsize, sizeof(rsize), 1, f.get()) != 1) return path + ": truncated header";
  if (rsize != sizeof(hal::LogRecord)) {
    return path + ": record size " + std::to_string(rsize) + " does not match this build (" +
           std::to_string(sizeof(hal::LogRecord)) + ")";
  }
  hal::LogRecord rec;
  std::size_t got = 0;
  while ((got = std::fread(&rec, 1, sizeof(rec), f.get())) == sizeof(rec)) out.records.push_back(rec);
  out.truncated = got != 0;
  return {};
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
