#include "irbl/hal/livox/packet_parser.hpp"

#include <cmath>

#include "irbl/hal/livox/byte_io.hpp"
#include "irbl/hal/livox/crc.hpp"

namespace irbl::hal::livox {

namespace {

constexpr float kMm = 0.001f;                                        // A3: type 1/3 in mm
constexpr float kCm = 0.01f;                                         // A3: type 2 in 10 mm
constexpr double kCentiDegToRad = 3.14159265358979323846 / 18000.0;  // A3: 0.01 deg

// Per-point time offsets: i * time_interval * 100 ns / dot_num (A2).
inline std::int64_t point_time(std::int64_t t0, std::int64_t interval_ns, std::uint32_t i, std::uint32_t n) {
  return t0 + (static_cast<std::int64_t>(i) * interval_ns) / static_cast<std::int64_t>(n);
}

// Types 1 and 2 differ only in the coordinate width and unit: int32 mm (14 bytes a point) or
// int16 cm (8 bytes); reflectivity and tag follow the three coordinates (A3).
template <std::size_t kStride, typename ReadCoord>
void decode_cartesian(const std::uint8_t* d, const PacketHeader& h, Point* out, ReadCoord read, float unit) {
  constexpr std::size_t kWidth = (kStride - 2) / 3;
  const std::int64_t t0 = static_cast<std::int64_t>(h.timestamp_ns);
  const std::int64_t dt = static_cast<std::int64_t>(h.time_interval) * kTimeIntervalUnitNs;
  for (std::uint32_t i = 0; i < h.dot_num; ++i, d += kStride) {
    Point& p = out[i];
    p.x = static_cast<float>(read(d)) * unit;
    p.y = static_cast<float>(read(d + kWidth)) * unit;
    p.z = static_cast<float>(read(d + 2 * kWidth)) * unit;
    p.reflectivity = d[3 * kWidth];
    p.tag = d[3 * kWidth + 1];
    p.t_ns = point_time(t0, dt, i, h.dot_num);
  }
}

void decode_cartesian_high(const std::uint8_t* d, const PacketHeader& h, Point* out) {
  static_assert(kCartesianHighSize == 14);
  decode_cartesian<kCartesianHighSize>(
      d, h, out, [](const std::uint8_t* b) { return le::i32(b); }, kMm);
}

void decode_cartesian_low(const std::uint8_t* d, const PacketHeader& h, Point* out) {
  static_assert(kCartesianLowSize == 8);
  decode_cartesian<kCartesianLowSize>(
      d, h, out, [](const std::uint8_t* b) { return le::i16(b); }, kCm);
}

// 0x11: each 28-byte shot is two type-1 records (LivoxLidarDoubleEchoRawPoint), both at the shot's time.
void decode_dual_return(const std::uint8_t* d, const PacketHeader& h, Point* out) {
  static_assert(kDualReturnSize == 2 * kCartesianHighSize);
  const std::int64_t t0 = static_cast<std::int64_t>(h.timestamp_ns);
  const std::int64_t dt = static_cast<std::int64_t>(h.time_interval) * kTimeIntervalUnitNs;
  for (std::uint32_t i = 0; i < h.dot_num; ++i, d += kDualReturnSize) {
    for (std::uint32_t r = 0; r < 2; ++r) {
      const std::uint8_t* e = d + r * kCartesianHighSize;
      Point& p = out[2 * i + r];
      p.x = static_cast<float>(le::i32(e)) * kMm;
      p.y = static_cast<float>(le::i32(e + 4)) * kMm;
      p.z = static_cast<float>(le::i32(e + 8)) * kMm;
      p.reflectivity = e[12];
      p.tag = e[13];
      p.t_ns = point_time(t0, dt, i, h.dot_num);
    }
  }
}

// A3: theta is the zenith angle (from +z), phi the azimuth (from +x towards +y).
void decode_spherical(const std::uint8_t* d, const PacketHeader& h, Point* out) {
  const std::int64_t t0 = static_cast<std::int64_t>(h.timestamp_ns);
  const std::int64_t dt = static_cast<std::int64_t>(h.time_interval) * kTimeIntervalUnitNs;
  for (std::uint32_t i = 0; i < h.dot_num; ++i, d += kSphericalSize) {
    Point& p = out[i];
    const double r = static_cast<double>(le::u32(d)) * 0.001;
    const double theta = static_cast<double>(le::u16(d + 4)) * kCentiDegToRad;
    const double phi = static_cast<double>(le::u16(d + 6)) * kCentiDegToRad;
    const double st = std::sin(theta);
    p.x = static_cast<float>(r * st * std::cos(phi));
    p.y = static_cast<float>(r * st * std::sin(phi));
    p.z = static_cast<float>(r * std::cos(theta));
    p.reflectivity = d[8];
    p.tag = d[9];
    p.t_ns = point_time(t0, dt, i, h.dot_num);
  }
}

}  // namespace

const char* to_string(ParseStatus s) {
  switch (s) {
    case ParseStatus::kOk:
      return "ok";
    case ParseStatus::kBadLength:
      return "bad_length";
    case ParseStatus::kBadVersion:
      return "bad_version";
    case ParseStatus::kUnknownType:
      return "unknown_type";
    case ParseStatus::kBadDotNum:
      return "bad_dot_num";
    case ParseStatus::kBadCrc:
      return "bad_crc";
    case ParseStatus::kOutOfOrder:
      return "out_of_order";
    case ParseStatus::kBadTimestamp:
      return "bad_timestamp";
  }
  return "unknown";
}

bool read_header(std::span<const std::uint8_t> dg, PacketHeader& h) {
  if (dg.size() < kHeaderSize) return false;
  const std::uint8_t* b = dg.data();
  h.version = b[kOffVersion];
  h.length = le::u16(b + kOffLength);
  h.time_interval = le::u16(b + kOffTimeInterval);
  h.dot_num = le::u16(b + kOffDotNum);
  h.udp_cnt = le::u16(b + kOffUdpCnt);
  h.frame_cnt = b[kOffFrameCnt];
  h.data_type = b[kOffDataType];
  h.time_type = b[kOffTimeType];
  h.crc32 = le::u32(b + kOffCrc32);
  h.timestamp_ns = le::u64(b + kOffTimestamp);
  return true;
}

ParseStatus parse_packet(std::span<const std::uint8_t> dg, CrcMode crc, ParsedPacket& out) {
  out.count = 0;
  PacketHeader& h = out.header;
  if (!read_header(dg, h)) return ParseStatus::kBadLength;
  // A2: `length` is the whole UDP payload from `version`: anything else is truncated or padded.
  if (h.length != dg.size()) return ParseStatus::kBadLength;
  if (h.version != kPacketVersion) return ParseStatus::kBadVersion;
  const std::size_t psize = point_size(h.data_type);
  if (psize == 0) return ParseStatus::kUnknownType;
  const std::size_t payload = dg.size() - kHeaderSize;
  if (h.data_type == static_cast<std::uint8_t>(DataType::kImu)) {
    // A3: one 24-byte record ("1 (implied)"); dot_num 0 is tolerated (unverified, fact-sheet gap).
    if (payload != kImuRecordSize || h.dot_num > 1) return ParseStatus::kBadDotNum;
  } else if (h.dot_num == 0 || payload != h.dot_num * psize ||
             h.dot_num > (h.data_type == static_cast<std::uint8_t>(DataType::kDualReturn) ? kDualReturnShotsPerPacket
                                                                                        : kPointsPerPacket)) {
    return ParseStatus::kBadDotNum;
  }
  // A2: CRC-32 over timestamp + data, i.e. bytes [28, length).
  out.crc = CrcOutcome::kNotChecked;
  if (crc != CrcMode::kIgnore) {
    if (h.crc32 == 0 && crc == CrcMode::kAllowZero) {
      out.crc = CrcOutcome::kZeroAccepted;
    } else {
      if (crc32(dg.subspan(kOffTimestamp)) != h.crc32) return ParseStatus::kBadCrc;
      out.crc = CrcOutcome::kVerified;
    }
  }
  // After the CRC: a timestamp corrupted in transit is a CRC reject; one that passes is a clock's.
  if (h.timestamp_ns >= kMaxTimestampNs) return ParseStatus::kBadTimestamp;
  const std::uint8_t* d = dg.data() + kHeaderSize;
  switch (static_cast<DataType>(h.data_type)) {
    case DataType::kImu: {
      ImuRecord& r = out.imu;
      r.t_ns = static_cast<std::int64_t>(h.timestamp_ns);
      for (int k = 0; k < 3; ++k) {
        r.gyro[static_cast<std::size_t>(k)] = le::f32(d + 4 * k);  // A3: rad/s
        r.accel[static_cast<std::size_t>(k)] =
            static_cast<float>(static_cast<double>(le::f32(d + 12 + 4 * k)) * kStandardGravity);  // A3: g
      }
      break;
    }
    case DataType::kCartesianHigh:
      decode_cartesian_high(d, h, out.points.data());
      break;
    case DataType::kCartesianLow:
      decode_cartesian_low(d, h, out.points.data());
      break;
    case DataType::kSpherical:
      decode_spherical(d, h, out.points.data());
      break;
    case DataType::kDualReturn:
      decode_dual_return(d, h, out.points.data());
      break;
  }
  if (!out.is_imu()) {
    out.count = h.data_type == static_cast<std::uint8_t>(DataType::kDualReturn) ? static_cast<std::uint16_t>(2 * h.dot_num)
                                                                                 : h.dot_num;
  }
  return ParseStatus::kOk;
}

ParseStatus PacketDecoder::decode(std::span<const std::uint8_t> dg, ParsedPacket& out) {
  ++counters_.datagrams;
  const ParseStatus st = parse_packet(dg, crc_, out);
  switch (st) {
    case ParseStatus::kOk:
      break;
    case ParseStatus::kBadLength:
      ++counters_.bad_length;
      return st;
    case ParseStatus::kBadVersion:
      ++counters_.bad_version;
      return st;
    case ParseStatus::kUnknownType:
      ++counters_.unknown_type;
      return st;
    case ParseStatus::kBadDotNum:
      ++counters_.bad_dot_num;
      return st;
    case ParseStatus::kBadCrc:
      ++counters_.bad_crc;
      return st;
    case ParseStatus::kOutOfOrder:
      ++counters_.out_of_order;
      return st;
    case ParseStatus::kBadTimestamp:
      ++counters_.bad_timestamp;
      return st;
  }
  // udp_cnt: +1 per packet, back to 0 at a frame start (A2). Forward jumps of less than half the
  // 16-bit range are gaps. A step back is a new frame whose first packets were lost when the
  // packet is newer than the last one (its cnt packets counted lost), or when the sensor's clock
  // went back more than a second (a restart); otherwise it is a stale or duplicated packet.
  Sequence& s = seq_[out.is_imu() ? 1 : 0];
  const std::uint16_t cnt = out.header.udp_cnt;
  const std::uint64_t ts = out.header.timestamp_ns;
  if (s.seen) {
    const std::uint16_t expected = static_cast<std::uint16_t>(s.last + 1);
    if (cnt != expected) {
      const std::uint16_t ahead = static_cast<std::uint16_t>(cnt - expected);
      if (cnt == 0) {
        ++counters_.restarts;
      } else if (ahead < 0x8000u) {
        ++counters_.gaps;
        counters_.lost_packets += ahead;
      } else if (ts > s.last_ts) {
        ++counters_.restarts;
        ++counters_.gaps;
        counters_.lost_packets += cnt;
      } else if (ts + kClockRestartNs < s.last_ts) {
        ++counters_.restarts;
      } else {
        ++counters_.out_of_order;
        return ParseStatus::kOutOfOrder;
      }
    }
  }
  s.seen = true;
  s.last = cnt;
  s.last_ts = ts;
  ++counters_.accepted;
  if (out.crc == CrcOutcome::kZeroAccepted) ++counters_.zero_crc;
  if (out.is_imu()) {
    ++counters_.imu_records;
  } else {
    counters_.points += out.count;
  }
  return ParseStatus::kOk;
}

}  // namespace irbl::hal::livox
