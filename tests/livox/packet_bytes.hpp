#pragma once
// Test-side byte builder for MID-360 packets, written from the fact sheet's A2 table and kept
// independent of the library's encoder (so parser tests do not check the code against itself).
#include <cstdint>
#include <cstring>
#include <vector>

namespace livox_test {

struct Bytes {
  std::vector<std::uint8_t> b;
  void u8(std::uint8_t v) { b.push_back(v); }
  void u16(std::uint16_t v) { for (int i = 0; i < 2; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i))); }
  void u32(std::uint32_t v) { for (int i = 0; i < 4; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i))); }
  void u64(std::uint64_t v) { for (int i = 0; i < 8; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i))); }
  void i16(std::int16_t v) { u16(static_cast<std::uint16_t>(v)); }
  void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  void f32(float v) { std::uint32_t u; std::memcpy(&u, &v, 4); u32(u); }
};

/// Header per A2: version, length, time_interval, dot_num, udp_cnt, frame_cnt, data_type,
/// time_type, 12 reserved, crc32, timestamp.
inline Bytes header(std::uint16_t length, std::uint16_t ti, std::uint16_t dot, std::uint16_t udp, std::uint8_t dtype,
                    std::uint8_t ttype, std::uint32_t crc, std::uint64_t ts) {
  Bytes h;
  h.u8(0);
  h.u16(length);
  h.u16(ti);
  h.u16(dot);
  h.u16(udp);
  h.u8(0);
  h.u8(dtype);
  h.u8(ttype);
  for (int i = 0; i < 12; ++i) h.u8(0);
  h.u32(crc);
  h.u64(ts);
  return h;
}

inline void set_crc(std::vector<std::uint8_t>& pkt, std::uint32_t crc) {
  for (int i = 0; i < 4; ++i) pkt[24 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(crc >> (8 * i));
}

}  // namespace livox_test
