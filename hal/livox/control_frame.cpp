#include "irbl/hal/livox/control_frame.hpp"

#include <algorithm>
#include <cstring>

#include "irbl/hal/livox/byte_io.hpp"
#include "irbl/hal/livox/crc.hpp"

namespace irbl::hal::livox {

const char* to_string(CommandStatus s) {
  switch (s) {
    case CommandStatus::kOk: return "ok";
    case CommandStatus::kBadLength: return "bad_length";
    case CommandStatus::kBadSof: return "bad_sof";
    case CommandStatus::kBadVersion: return "bad_version";
    case CommandStatus::kBadHeaderCrc: return "bad_header_crc";
    case CommandStatus::kBadDataCrc: return "bad_data_crc";
  }
  return "unknown";
}

// A2c offsets: sof 0, version 1, length 2, seq 4, cmd_id 8, cmd_type 10, sender 11, rsvd 12..17,
// crc16 18 (over bytes 0..17), crc32 20 (over data; 0 when there is none), data 24.
std::size_t encode_command(const CommandFrame& f, std::span<std::uint8_t> out) {
  const std::size_t len = kCmdHeaderSize + f.data.size();
  if (len > kCmdMaxLength || out.size() < len) return 0;
  std::uint8_t* b = out.data();
  b[0] = kCmdSof;
  b[1] = 0;
  le::put16(b + 2, static_cast<std::uint16_t>(len));
  le::put32(b + 4, f.seq);
  le::put16(b + 8, f.cmd_id);
  b[10] = f.cmd_type;
  b[11] = f.sender;
  std::fill(b + 12, b + 18, std::uint8_t{0});
  le::put16(b + 18, crc16_ccitt_false(out.first(18)));
  if (!f.data.empty()) std::memcpy(b + kCmdHeaderSize, f.data.data(), f.data.size());
  le::put32(b + 20, f.data.empty() ? 0u : crc32(out.subspan(kCmdHeaderSize, f.data.size())));
  return len;
}

CommandStatus parse_command(std::span<const std::uint8_t> bytes, CommandFrame& out) {
  if (bytes.size() < kCmdHeaderSize) return CommandStatus::kBadLength;
  const std::uint8_t* b = bytes.data();
  if (b[0] != kCmdSof) return CommandStatus::kBadSof;
  if (b[1] != 0) return CommandStatus::kBadVersion;
  const std::uint16_t len = le::u16(b + 2);
  if (len != bytes.size() || len > kCmdMaxLength) return CommandStatus::kBadLength;
  if (crc16_ccitt_false(bytes.first(18)) != le::u16(b + 18)) return CommandStatus::kBadHeaderCrc;
  const std::span<const std::uint8_t> data = bytes.subspan(kCmdHeaderSize);
  const std::uint32_t want = data.empty() ? 0u : crc32(data);
  if (want != le::u32(b + 20)) return CommandStatus::kBadDataCrc;
  out.seq = le::u32(b + 4);
  out.cmd_id = le::u16(b + 8);
  out.cmd_type = b[10];
  out.sender = b[11];
  out.data = data;
  return CommandStatus::kOk;
}

bool KeyValueWriter::add(std::uint16_t key, std::span<const std::uint8_t> value) {
  if (!ok_ || buf_.size() < 4 || used_ + 4 + value.size() > buf_.size()) return ok_ = false;
  le::put16(buf_.data() + used_, key);
  le::put16(buf_.data() + used_ + 2, static_cast<std::uint16_t>(value.size()));
  if (!value.empty()) std::memcpy(buf_.data() + used_ + 4, value.data(), value.size());
  used_ += 4 + value.size();
  ++count_;
  le::put16(buf_.data(), count_);
  le::put16(buf_.data() + 2, 0);
  return true;
}

bool KeyValueWriter::add_host_ip(std::uint16_t key, const std::uint8_t ip[4], std::uint16_t host_port,
                                 std::uint16_t lidar_port) {
  std::uint8_t v[8];
  std::memcpy(v, ip, 4);
  le::put16(v + 4, host_port);
  le::put16(v + 6, lidar_port);
  return add(key, v);
}

}  // namespace irbl::hal::livox
