#pragma once
// Reader of the binary flight log written by hal/linux FileLogWriter: "IRBLLOG1", u32 header
// length, header text, u32 record size, then whole hal::LogRecord records (host byte order).
#include <cstdint>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include "irbl/hal/log_sink.hpp"

namespace irbl::app {

struct FlightLog {
  std::string header;
  std::vector<hal::LogRecord> records;
  bool truncated = false;  ///< the file ended inside a record (the partial record is not returned)
};

/// Longest header text taken (the writer puts the build identity there, well under this).
inline constexpr std::uint32_t kMaxFlightLogHeader = 1u << 20;

/// Empty string on success, else why the file is not a flight log; `out` is only written on success.
std::string read_flight_log(const std::string& path, FlightLog& out);
/// Same on the file's bytes.
std::string parse_flight_log(std::span<const std::uint8_t> bytes, FlightLog& out);
/// Writes CSV: stamp_ns,kind,robot,seq,v0..v11.
void write_flight_log_csv(const FlightLog& log, std::FILE* out);

}  // namespace irbl::app
