// libFuzzer entry point for the MID-360 point/IMU datagrams (fact sheet A2, A3). The input is one
// or more datagrams back to back, each cut at its own `length` field (the rest of the input when
// that does not fit), so one captured datagram is an input as it is.
// The whole input as one datagram, in every CRC mode:
//  - the CRC mode changes nothing but the CRC verdict;
//  - an accepted packet holds exactly the points its bytes carry (36 + n * size = length, n <= 96;
//    dual return: n <= 48 shots, two points each), timed from the packet stamp across time_interval;
//  - its records, re-encoded by packet_encoder, parse (CRC required) to the same packet.
// The datagrams as a stream, through PacketDecoder and FrameAssembler as in the receiver:
//  - every datagram is counted once: accepted, or under one reject reason;
//  - every point of an accepted packet ends in one place: a frame or one assembler counter.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <span>

#include "fuzz_check.hpp"
#include "irbl/hal/livox/byte_io.hpp"
#include "irbl/hal/livox/frame_assembler.hpp"
#include "irbl/hal/livox/packet_encoder.hpp"
#include "irbl/hal/livox/packet_parser.hpp"

namespace lv = irbl::hal::livox;

namespace {

constexpr std::int64_t kWindowNs = 100'000'000;

// The assembler's frame pool is large (cap::kLidarFramePool scans): made once. Each input starts
// from the same state: every frame back in the pool, no window open, a fresh de-skew.
struct State {
  lv::GyroDeskew deskew;
  lv::FrameAssembler assembler{kWindowNs, &deskew};
  lv::ParsedPacket pkt, ref, again;
  std::array<std::uint8_t, lv::kMaxPacketSize> buf{};
};
State& state() {
  static const std::unique_ptr<State> s = std::make_unique<State>();
  return *s;
}

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool same_points(const lv::ParsedPacket& a, const lv::ParsedPacket& b) {
  if (a.count != b.count) return false;
  for (std::size_t i = 0; i < a.count; ++i) {
    const lv::Point &p = a.points[i], &q = b.points[i];
    if (!same_bits(p.x, q.x) || !same_bits(p.y, q.y) || !same_bits(p.z, q.z) || p.reflectivity != q.reflectivity ||
        p.tag != q.tag || p.t_ns != q.t_ns)
      return false;
  }
  if (a.is_imu()) {
    for (std::size_t k = 0; k < 3; ++k)
      if (!same_bits(a.imu.gyro[k], b.imu.gyro[k]) || !same_bits(a.imu.accel[k], b.imu.accel[k])) return false;
    if (a.imu.t_ns != b.imu.t_ns) return false;
  }
  return true;
}

// Re-encodes an accepted packet from its own records; 0 when the type has no encoder input here.
std::size_t reencode(std::span<const std::uint8_t> dg, const lv::PacketHeader& h, std::span<std::uint8_t> out) {
  const lv::EncodeHeader eh{h.time_interval, h.udp_cnt, h.frame_cnt, h.time_type, h.timestamp_ns, true};
  const std::uint8_t* d = dg.data() + lv::kHeaderSize;
  const std::size_t n = h.dot_num;
  switch (static_cast<lv::DataType>(h.data_type)) {
    case lv::DataType::kImu: {
      lv::ImuRaw r;
      for (std::size_t k = 0; k < 3; ++k) {
        r.gyro[k] = lv::le::f32(d + 4 * k);
        r.accel_g[k] = lv::le::f32(d + 12 + 4 * k);
      }
      return lv::encode_imu(eh, r, out);
    }
    case lv::DataType::kCartesianHigh: {
      std::array<lv::CartesianHighRaw, lv::kPointsPerPacket> p{};
      for (std::size_t i = 0; i < n; ++i, d += lv::kCartesianHighSize)
        p[i] = {lv::le::i32(d), lv::le::i32(d + 4), lv::le::i32(d + 8), d[12], d[13]};
      return lv::encode_cartesian_high(eh, std::span(p.data(), n), out);
    }
    case lv::DataType::kCartesianLow: {
      std::array<lv::CartesianLowRaw, lv::kPointsPerPacket> p{};
      for (std::size_t i = 0; i < n; ++i, d += lv::kCartesianLowSize)
        p[i] = {lv::le::i16(d), lv::le::i16(d + 2), lv::le::i16(d + 4), d[6], d[7]};
      return lv::encode_cartesian_low(eh, std::span(p.data(), n), out);
    }
    case lv::DataType::kSpherical: {
      std::array<lv::SphericalRaw, lv::kPointsPerPacket> p{};
      for (std::size_t i = 0; i < n; ++i, d += lv::kSphericalSize)
        p[i] = {lv::le::u32(d), lv::le::u16(d + 4), lv::le::u16(d + 6), d[8], d[9]};
      return lv::encode_spherical(eh, std::span(p.data(), n), out);
    }
    case lv::DataType::kDualReturn: {
      std::array<lv::DualReturnRaw, lv::kDualReturnShotsPerPacket> p{};
      for (std::size_t i = 0; i < n; ++i, d += lv::kDualReturnSize) {
        p[i].first = {lv::le::i32(d), lv::le::i32(d + 4), lv::le::i32(d + 8), d[12], d[13]};
        p[i].second = {lv::le::i32(d + 14), lv::le::i32(d + 18), lv::le::i32(d + 22), d[26], d[27]};
      }
      return lv::encode_dual_return(eh, std::span(p.data(), n), out);
    }
  }
  return 0;
}

void check_one_datagram(std::span<const std::uint8_t> dg, State& s) {
  const lv::ParseStatus ignore = lv::parse_packet(dg, lv::CrcMode::kIgnore, s.ref);
  IRBL_FUZZ_CHECK(irbl::fuzz::named(lv::to_string(ignore)));
  for (const lv::CrcMode m : {lv::CrcMode::kRequire, lv::CrcMode::kAllowZero}) {
    const lv::ParseStatus st = lv::parse_packet(dg, m, s.pkt);
    IRBL_FUZZ_CHECK(st == ignore || st == lv::ParseStatus::kBadCrc);
    if (st == lv::ParseStatus::kOk) IRBL_FUZZ_CHECK(same_points(s.pkt, s.ref));
  }
  if (ignore != lv::ParseStatus::kOk) return;
  const lv::PacketHeader& h = s.ref.header;
  IRBL_FUZZ_CHECK(h.length == dg.size());
  if (s.ref.is_imu()) {
    IRBL_FUZZ_CHECK(s.ref.count == 0 && dg.size() == lv::kImuPacketSize);
  } else {
    const bool dual = h.data_type == static_cast<std::uint8_t>(lv::DataType::kDualReturn);
    IRBL_FUZZ_CHECK(s.ref.count == (dual ? 2 : 1) * h.dot_num && s.ref.count >= 1 && s.ref.count <= lv::kPointsPerPacket);
    IRBL_FUZZ_CHECK(lv::kHeaderSize + h.dot_num * lv::point_size(h.data_type) == dg.size());
    const auto t0 = static_cast<std::int64_t>(h.timestamp_ns);
    const std::int64_t span_ns = static_cast<std::int64_t>(h.time_interval) * lv::kTimeIntervalUnitNs;
    for (std::size_t i = 0; i < s.ref.count; ++i) {
      const std::int64_t t = s.ref.points[i].t_ns;
      IRBL_FUZZ_CHECK(t >= t0 && (t - t0 < span_ns || (span_ns == 0 && t == t0)));
      if (i > 0) IRBL_FUZZ_CHECK(t >= s.ref.points[i - 1].t_ns);
    }
  }
  const std::size_t len = reencode(dg, h, s.buf);
  IRBL_FUZZ_CHECK(len == dg.size());
  IRBL_FUZZ_CHECK(lv::parse_packet(std::span(s.buf.data(), len), lv::CrcMode::kRequire, s.again) ==
                  lv::ParseStatus::kOk);
  IRBL_FUZZ_CHECK(same_points(s.again, s.ref));
  const lv::PacketHeader& g = s.again.header;
  IRBL_FUZZ_CHECK(g.time_interval == h.time_interval && g.udp_cnt == h.udp_cnt && g.frame_cnt == h.frame_cnt &&
                  g.data_type == h.data_type && g.time_type == h.time_type && g.timestamp_ns == h.timestamp_ns);
}

// Takes every complete frame off the assembler; returns the points they hold.
std::uint64_t drain(lv::FrameAssembler& a, std::uint64_t& frames) {
  std::uint64_t points = 0;
  while (const irbl::hal::LidarFrame* f = a.acquire_next_frame()) {
    IRBL_FUZZ_CHECK(f->count <= irbl::cap::kMaxScanPoints);
    for (std::uint32_t i = 0; i < f->count; ++i)
      IRBL_FUZZ_CHECK(f->points[i].dt_ns >= 0 && f->points[i].dt_ns < kWindowNs);
    points += f->count;
    ++frames;
    a.release_frame(f);
  }
  return points;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  State& s = state();
  const std::span<const std::uint8_t> in(data, size);
  check_one_datagram(in, s);

  s.deskew = lv::GyroDeskew{kWindowNs};
  lv::PacketDecoder decoder(lv::CrcMode::kAllowZero);
  const lv::AssemblerCounters before = s.assembler.counters();
  std::uint64_t datagrams = 0, points_in = 0, points_out = 0, frames = 0;
  for (std::size_t off = 0; off < size;) {
    const std::size_t rest = size - off;
    const std::size_t length = rest >= 3 ? lv::le::u16(data + off + lv::kOffLength) : 0;
    const std::size_t n = length >= 1 && length <= rest ? length : rest;
    ++datagrams;
    const lv::ParseStatus st = decoder.decode(in.subspan(off, n), s.pkt);
    IRBL_FUZZ_CHECK(irbl::fuzz::named(lv::to_string(st)));
    if (st == lv::ParseStatus::kOk) {
      points_in += s.pkt.count;
      s.assembler.add_packet(s.pkt);
      points_out += drain(s.assembler, frames);
    }
    off += n;
  }
  s.assembler.flush();
  points_out += drain(s.assembler, frames);

  const lv::ParserCounters& c = decoder.counters();
  IRBL_FUZZ_CHECK(c.datagrams == datagrams && c.accepted + c.rejected() == datagrams);
  IRBL_FUZZ_CHECK(c.points == points_in);
  const lv::AssemblerCounters& a = s.assembler.counters();
  IRBL_FUZZ_CHECK(a.frames_published - before.frames_published == frames);
  IRBL_FUZZ_CHECK(a.points_no_buffer == before.points_no_buffer);  // drained after every packet
  IRBL_FUZZ_CHECK(points_in == points_out + (a.points_frame_full - before.points_frame_full) +
                                   (a.points_late - before.points_late) +
                                   (a.points_no_return - before.points_no_return));
  return 0;
}
