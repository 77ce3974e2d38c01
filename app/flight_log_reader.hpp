#pragma once
// Reader of the binary flight log written by hal/linux FileLogWriter.
#include <cstdio>
#include <string>
#include <vector>

#include "irbl/hal/log_sink.hpp"

namespace irbl::app {

struct FlightLog {
  std::string header;
  std::vector<hal::LogRecord> records;
  bool truncated = false;  ///< the file ended inside a record (the partial record is not returned)
};

/// Empty string on success, else why the file is not a flight log.
std::string read_flight_log(const std::string& path, FlightLog& out);
/// Writes CSV: stamp_ns,kind,robot,seq,v0..v11.
void write_flight_log_csv(const FlightLog& log, std::FILE* out);

}  // namespace irbl::app
