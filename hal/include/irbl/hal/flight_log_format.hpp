#pragma once
// On-disk layout of the binary flight log (format 2), shared by the writer (hal/linux
// FileLogWriter) and the reader (app/flight_log_reader). Host byte order (every target is
// little-endian); no padding anywhere.
//
//   file   := header frame*
//   header := "IRBLLOG2" | u32 text_len | text (build identity) | u32 frame_size (128)
//             | u32 CRC-32 of every header byte before it
//   frame  := u32 sync "IRBF" | u32 CRC-32 of bytes 8..127 | u64 seq | hal::LogRecord (112 bytes)
//
// seq is one counter over the whole file, given by the writer thread in the order it writes:
// consecutive frames on disk have consecutive seq, so a reader counts exactly how many frames
// between two good ones were lost (torn, corrupt, or dropped by a failed write), whichever
// producer made them. Ring drops before the writer show in the producers' own LogRecord::seq.
// The sync word lets a reader find the next frame after damaged bytes.
// What a record's kind and values mean is the record-kind table, app/flight/flight_log_format.hpp.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "irbl/hal/log_sink.hpp"
#include "irbl/support/crc32.hpp"

namespace irbl::hal {

inline constexpr char kFlightLogMagic[8] = {'I', 'R', 'B', 'L', 'L', 'O', 'G', '2'};
/// The first 7 magic bytes name the family; the 8th is the format version.
inline constexpr std::size_t kFlightLogFamilyLen = 7;
inline constexpr char kFlightLogFrameSync[4] = {'I', 'R', 'B', 'F'};
/// Longest header text a reader takes (the writer puts the build identity there, well under this).
inline constexpr std::uint32_t kMaxFlightLogHeaderText = 1u << 20;

struct LogFrame {
  char sync[4] = {};
  std::uint32_t crc = 0;  ///< CRC-32 of seq and record
  std::uint64_t seq = 0;
  LogRecord record;
};
static_assert(sizeof(LogRecord) == 112, "LogRecord layout is part of the file format");
static_assert(sizeof(LogFrame) == 128, "LogFrame layout is part of the file format");
inline constexpr std::size_t kFlightLogCrcOffset = 8;  ///< the frame CRC covers bytes 8..127

/// CRC-32 over a frame's bytes after its CRC field (seq and record).
inline std::uint32_t log_frame_crc(const std::uint8_t* frame_bytes) {
  return crc32(frame_bytes + kFlightLogCrcOffset, sizeof(LogFrame) - kFlightLogCrcOffset);
}

/// A whole frame for `rec` with sequence number `seq`, its sync word and CRC filled in.
inline LogFrame make_log_frame(std::uint64_t seq, const LogRecord& rec) {
  LogFrame f;
  std::memcpy(f.sync, kFlightLogFrameSync, sizeof f.sync);
  f.seq = seq;
  f.record = rec;
  f.crc = log_frame_crc(reinterpret_cast<const std::uint8_t*>(&f));
  return f;
}

/// The header bytes for `text`: magic, text length, text, frame size, CRC of all of it.
inline std::string encode_flight_log_header(const std::string& text) {
  std::string h(kFlightLogMagic, sizeof kFlightLogMagic);
  auto put_u32 = [&h](std::uint32_t v) { h.append(reinterpret_cast<const char*>(&v), sizeof v); };
  put_u32(static_cast<std::uint32_t>(text.size()));
  h += text;
  put_u32(static_cast<std::uint32_t>(sizeof(LogFrame)));
  put_u32(crc32(reinterpret_cast<const std::uint8_t*>(h.data()), h.size()));
  return h;
}

}  // namespace irbl::hal
