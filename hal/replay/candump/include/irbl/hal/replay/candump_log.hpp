#pragma once
// can-utils log format, one frame per line, as `candump -l` / `candump -L` write it and
// `canplayer` reads it (can-utils lib.c: "(sec.usec) iface ID#DATA"):
//   (1436509052.249713) vcan0 1004060A#E80F407B82E80FC0
// 29-bit IDs have 8 hex digits, 11-bit IDs 3; `#R` marks a remote frame; error frames carry
// CAN_ERR_FLAG (0x20000000) in an 8-digit ID. CAN FD lines (`##`) are refused (typed).
// Pure functions on text: no allocation, no I/O.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "irbl/hal/can_frame.hpp"

namespace irbl::hal {

enum class CandumpError : std::uint8_t {
  kOk = 0,
  kEmpty,         ///< blank or comment line (skip)
  kBadTimestamp,  ///< not "(sec.usec)" with 6 digits of usec, or later than 2262 (ns overflow int64)
  kBadInterface,
  kBadId,
  kBadData,       ///< odd digit count, non-hex, more than 8 bytes
  kCanFd,         ///< "##": CAN FD, not handled
  kOutputTooSmall,
};
const char* to_string(CandumpError e);

struct CandumpRecord {
  std::int64_t stamp_us = 0;      ///< (sec.usec) as microseconds
  std::string_view iface;         ///< points into the parsed line
  CanFrame frame;
};

/// Parses one line (without or with its trailing newline).
[[nodiscard]] CandumpError parse_candump_line(std::string_view line, CandumpRecord& out);
/// Formats one line with a trailing '\n' into `out`; `len` = characters written.
[[nodiscard]] CandumpError format_candump_line(std::int64_t stamp_us, std::string_view iface, const CanFrame& f,
                                               std::span<char> out, std::size_t& len);
/// Longest line: "(" 20 "." 6 ") " iface(15) " " 8 "#" 16 "\n".
inline constexpr std::size_t kCandumpMaxLine = 80;

}  // namespace irbl::hal
