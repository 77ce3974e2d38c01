#include "irbl/hal/replay/candump_log.hpp"

#include <limits>

namespace irbl::hal {

const char* to_string(CandumpError e) {
  switch (e) {
    case CandumpError::kOk: return "ok";
    case CandumpError::kEmpty: return "empty line";
    case CandumpError::kBadTimestamp: return "bad timestamp";
    case CandumpError::kBadInterface: return "bad interface";
    case CandumpError::kBadId: return "bad CAN ID";
    case CandumpError::kBadData: return "bad data";
    case CandumpError::kCanFd: return "CAN FD frame";
    case CandumpError::kOutputTooSmall: return "output too small";
  }
  return "?";
}

namespace {
constexpr std::uint32_t kErrFlag = 0x2000'0000U;  // CAN_ERR_FLAG as candump prints it (linux/can.h)
// Latest stamp whose nanoseconds (CanFrame::stamp_ns) fit an int64: 2262-04-11.
constexpr std::int64_t kMaxStampUs = std::numeric_limits<std::int64_t>::max() / 1000;

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}
bool parse_uint(std::string_view s, std::int64_t& v) {
  if (s.empty() || s.size() > 18) return false;
  v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + (c - '0');
  }
  return true;
}
}  // namespace

CandumpError parse_candump_line(std::string_view line, CandumpRecord& out) {
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r' || line.back() == ' ')) line.remove_suffix(1);
  while (!line.empty() && line.front() == ' ') line.remove_prefix(1);
  if (line.empty() || line.front() == '#') return CandumpError::kEmpty;
  // (sec.usec)
  if (line.front() != '(') return CandumpError::kBadTimestamp;
  const std::size_t close = line.find(')');
  if (close == std::string_view::npos) return CandumpError::kBadTimestamp;
  const std::string_view ts = line.substr(1, close - 1);
  const std::size_t dot = ts.find('.');
  std::int64_t sec = 0, usec = 0;
  if (dot == std::string_view::npos || ts.size() - dot - 1 != 6 || !parse_uint(ts.substr(0, dot), sec) ||
      !parse_uint(ts.substr(dot + 1), usec))
    return CandumpError::kBadTimestamp;
  if (sec > kMaxStampUs / 1'000'000 || sec * 1'000'000 + usec > kMaxStampUs) return CandumpError::kBadTimestamp;
  line.remove_prefix(close + 1);
  if (line.empty() || line.front() != ' ') return CandumpError::kBadInterface;
  line.remove_prefix(1);
  // iface
  const std::size_t sp = line.find(' ');
  if (sp == 0 || sp == std::string_view::npos || sp > 15) return CandumpError::kBadInterface;
  const std::string_view iface = line.substr(0, sp);
  line.remove_prefix(sp + 1);
  // ID#DATA
  const std::size_t hash = line.find('#');
  if (hash == std::string_view::npos) return CandumpError::kBadId;
  const std::string_view id = line.substr(0, hash);
  if (id.size() != 3 && id.size() != 8) return CandumpError::kBadId;
  std::uint32_t idv = 0;
  for (char c : id) {
    const int h = hex_value(c);
    if (h < 0) return CandumpError::kBadId;
    idv = (idv << 4) | static_cast<std::uint32_t>(h);
  }
  CanFrame f;
  if (id.size() == 3) {
    if (idv > CanFrame::kMaxStandardId) return CandumpError::kBadId;
    f.flags = 0;
    f.id = idv;
  } else {
    f.flags = CanFrame::kExtended;
    if ((idv & kErrFlag) != 0) f.flags = static_cast<std::uint8_t>(f.flags | CanFrame::kError);
    if ((idv & 0xC000'0000U) != 0) return CandumpError::kBadId;  // EFF/RTR flags are not printed in the ID
    f.id = idv & CanFrame::kMaxExtendedId;
  }
  std::string_view data = line.substr(hash + 1);
  if (!data.empty() && data.front() == '#') return CandumpError::kCanFd;
  if (!data.empty() && (data.front() == 'R' || data.front() == 'r')) {
    f.flags = static_cast<std::uint8_t>(f.flags | CanFrame::kRemote);
    f.len = 0;
    if (data.size() == 2 && data[1] >= '0' && data[1] <= '8') f.len = static_cast<std::uint8_t>(data[1] - '0');
    else if (data.size() != 1) return CandumpError::kBadData;
  } else {
    if (data.size() % 2 != 0 || data.size() > 16) return CandumpError::kBadData;
    for (std::size_t i = 0; i < data.size(); i += 2) {
      const int hi = hex_value(data[i]), lo = hex_value(data[i + 1]);
      if (hi < 0 || lo < 0) return CandumpError::kBadData;
      f.data[i / 2] = static_cast<std::uint8_t>((hi << 4) | lo);
    }
    f.len = static_cast<std::uint8_t>(data.size() / 2);
  }
  out.stamp_us = sec * 1'000'000 + usec;
  out.iface = iface;
  f.stamp_ns = out.stamp_us * 1000;
  out.frame = f;
  return CandumpError::kOk;
}

CandumpError format_candump_line(std::int64_t stamp_us, std::string_view iface, const CanFrame& f,
                                 std::span<char> out, std::size_t& len) {
  if (iface.empty() || iface.size() > 15 || f.len > 8) return CandumpError::kBadInterface;
  if (out.size() < kCandumpMaxLine) return CandumpError::kOutputTooSmall;
  if (stamp_us < 0) return CandumpError::kBadTimestamp;
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::size_t n = 0;
  auto put = [&](char c) { out[n++] = c; };
  auto put_dec = [&](std::int64_t v, int min_digits) {
    char tmp[20];
    int k = 0;
    do {
      tmp[k++] = static_cast<char>('0' + v % 10);
      v /= 10;
    } while (v > 0 && k < 20);
    while (k < min_digits) tmp[k++] = '0';
    while (k > 0) put(tmp[--k]);
  };
  put('(');
  put_dec(stamp_us / 1'000'000, 10);  // candump prints %010ld.%06ld
  put('.');
  put_dec(stamp_us % 1'000'000, 6);
  put(')');
  put(' ');
  for (char c : iface) put(c);
  put(' ');
  if (f.extended() || f.error()) {
    std::uint32_t id = f.id & CanFrame::kMaxExtendedId;
    if (f.error()) id |= kErrFlag;
    for (int s = 28; s >= 0; s -= 4) put(kHex[(id >> s) & 0xFU]);
  } else {
    for (int s = 8; s >= 0; s -= 4) put(kHex[(f.id >> s) & 0xFU]);
  }
  put('#');
  if (f.remote()) {
    put('R');
    if (f.len > 0) put(static_cast<char>('0' + f.len));
  } else {
    for (std::size_t i = 0; i < f.len; ++i) {
      put(kHex[f.data[i] >> 4]);
      put(kHex[f.data[i] & 0xFU]);
    }
  }
  put('\n');
  len = n;
  return CandumpError::kOk;
}

}  // namespace irbl::hal
