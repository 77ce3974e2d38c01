#pragma once
// Reader of the binary flight log written by hal/linux FileLogWriter (layout:
// irbl/hal/flight_log_format.hpp). It refuses what is not a format-2 log with a typed error, and
// otherwise recovers every whole frame whose sync word and CRC are good, wherever it is.
//
// Recovery: frames are read in order. Bytes that do not start a good frame (bad sync or CRC) open
// a damaged span; the reader looks for the next good frame byte by byte (a sync word whose CRC
// holds) and skips the span. A span between good frames counts ceil(bytes / 128) corrupt frames.
// Bytes after the last good frame are a torn tail when fewer than a frame (a write cut by a
// crash); a longer trailing span counts floor(bytes / 128) corrupt frames and its remainder as
// the torn tail (the writer keeps the file a dense run of frames). The writer's sequence number
// names what was lost: each jump between consecutive good frames is a gap. Any input, any size:
// linear time, no crash.
#include <cstdint>
#include <cstdio>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "flight/flight_log_format.hpp"
#include "irbl/hal/flight_log_format.hpp"

namespace irbl::app {

enum class FlightLogError : std::uint8_t {
  kNone = 0,
  kCannotOpen,
  kReadError,
  kBadMagic,           ///< not an iRBL flight log
  kUnsupportedFormat,  ///< an iRBL flight log of another format version ("IRBLLOG1": stdio records)
  kTruncatedHeader,    ///< the file ends inside the header (a crash right at the start: no record yet)
  kBadHeaderLength,    ///< header text longer than hal::kMaxFlightLogHeaderText
  kBadHeaderCrc,       ///< header bytes damaged
  kFrameSizeMismatch,  ///< the header's frame size is not this build's sizeof(hal::LogFrame)
};
const char* to_string(FlightLogError e);

struct FlightLogStatus {
  FlightLogError error = FlightLogError::kNone;
  std::string message;  ///< what is wrong, for people (with the path when read from a file)
  [[nodiscard]] bool ok() const { return error == FlightLogError::kNone; }
};

/// One recovered frame: the writer's sequence number and the record.
struct FlightLogEntry {
  std::uint64_t seq = 0;
  hal::LogRecord record;
};

/// Sequence numbers first .. first + count - 1 are missing between two good frames (or before the
/// first one).
struct FlightLogGap {
  std::uint64_t first = 0;
  std::uint64_t count = 0;
};

/// What the reader met besides good frames; all zero and empty for an intact log.
struct FlightLogDamage {
  std::uint32_t torn_tail_bytes = 0;  ///< bytes of a partial last frame (0: ends on a frame)
  std::uint64_t corrupt_spans = 0;    ///< runs of damaged bytes skipped (bad sync or CRC)
  std::uint64_t corrupt_frames = 0;   ///< frames those runs held (see the recovery rule above)
  std::uint64_t skipped_bytes = 0;    ///< bytes in those runs (torn tail not included)
  std::uint64_t missing_frames = 0;   ///< sum of the gaps' counts
  std::uint64_t out_of_order = 0;     ///< good frames whose seq is not above the previous one's
  std::vector<FlightLogGap> gaps;
  [[nodiscard]] bool clean() const {
    return torn_tail_bytes == 0 && corrupt_spans == 0 && missing_frames == 0 && out_of_order == 0;
  }
};

struct FlightLog {
  std::string header;
  std::vector<FlightLogEntry> records;
  FlightLogDamage damage;
  /// Sequence number of the last good frame (none without one).
  [[nodiscard]] std::optional<std::uint64_t> last_seq() const {
    if (records.empty()) return std::nullopt;
    return records.back().seq;
  }
};

/// `out` is only written when the result is ok().
FlightLogStatus read_flight_log(const std::string& path, FlightLog& out);
/// Same on the file's bytes.
FlightLogStatus parse_flight_log(std::span<const std::uint8_t> bytes, FlightLog& out);
/// Writes CSV: log_seq,stamp_ns,kind,robot,seq,v0..v11 (log_seq: the writer's; seq: the producer's).
/// With `only`, the records of that kind alone: log_seq,stamp_ns,robot,seq and its named fields.
void write_flight_log_csv(const FlightLog& log, std::FILE* out, const LogKindInfo* only = nullptr);
/// One line for people: records, last seq, torn tail, corrupt frames, gaps.
std::string describe_flight_log(const FlightLog& log);

}  // namespace irbl::app
