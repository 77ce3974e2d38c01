#pragma once
// Log sink: fixed-size records pushed from RT code, written out by a non-RT thread. write() never
// blocks; a full ring drops the record and counts it.
#include <cstdint>

namespace irbl::hal {

struct LogRecord {
  std::int64_t stamp_ns = 0;
  std::uint16_t kind = 0;   ///< record type (LogKind in app/flight/flight_log_format.hpp)
  std::uint16_t robot = 0;
  std::uint32_t seq = 0;    ///< the producer's own count: a gap is a record its sink dropped
  double values[12] = {};   ///< record payload, meaning set by `kind`
};

class LogSink {
 public:
  virtual ~LogSink() = default;
  /// Non-blocking; false when the record was dropped (counted by the sink).
  virtual bool write(const LogRecord& rec) = 0;
  [[nodiscard]] virtual std::uint64_t dropped() const = 0;
};

}  // namespace irbl::hal
