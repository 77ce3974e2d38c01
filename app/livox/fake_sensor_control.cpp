#include "fake_sensor_control.hpp"

#include <algorithm>
#include <cstring>

#include "irbl/hal/livox/byte_io.hpp"
#include "irbl/hal/livox/control_frame.hpp"

namespace irbl::app {

namespace lv = hal::livox;

namespace {

constexpr std::uint16_t kCmdPush = 0x0102;    // MID-360 protocol: LiDAR information push
constexpr std::uint16_t kCmdReboot = 0x0200;  // MID-360 protocol: request reboot device
constexpr std::uint8_t kDevTypeMid360 = 9;    // fact sheet A1: kLivoxLidarTypeMid360
constexpr std::size_t kMaxData = lv::kCmdMaxLength - lv::kCmdHeaderSize;

struct KeySpec {
  std::uint16_t key;
  std::uint8_t len;
  bool writable;
};
// Value lengths from the MID-360 protocol's key table (0x0021 from Livox-SDK2's DirectLidarStateInfo).
constexpr KeySpec kKeys[] = {
    {key::kPclDataType, 1, true},      {key::kPatternMode, 1, true},       {key::kLidarIpCfg, 12, true},
    {key::kStateInfoHostIpCfg, 8, true}, {key::kPointHostIpCfg, 8, true}, {key::kImuHostIpCfg, 8, true},
    {key::kInstallAttitude, 24, true}, {key::kFovCfg0, 20, true},         {key::kFovCfg1, 20, true},
    {key::kFovCfgEn, 1, true},         {key::kDetectMode, 1, true},       {key::kFuncIoCfg, 4, true},
    {key::kWorkTgtMode, 1, true},      {key::kImuDataEn, 1, true},        {key::kEscMode, 1, true},
    {key::kSn, 16, false},             {key::kProductInfo, 64, false},    {key::kVersionApp, 4, false},
    {key::kVersionLoader, 4, false},   {key::kVersionHardware, 4, false}, {key::kMac, 6, false},
    {key::kCurWorkState, 1, false},    {key::kCoreTemp, 4, false},        {key::kPowerUpCnt, 4, false},
    {key::kLocalTimeNow, 8, false},    {key::kLastSyncTime, 8, false},    {key::kTimeOffset, 8, false},
    {key::kTimeSyncType, 1, false},    {key::kLidarDiagStatus, 2, false}, {key::kFwType, 1, false},
    {key::kHmsCode, 32, false},
};

const KeySpec* find_key(std::uint16_t k) {
  for (const KeySpec& s : kKeys)
    if (s.key == k) return &s;
  return nullptr;
}

void put_ip(std::uint8_t* p, std::uint32_t ip) {  // network order: a.b.c.d -> p[0] = a
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(ip >> (24 - 8 * i));
}
std::uint32_t get_ip(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) << 24 | static_cast<std::uint32_t>(p[1]) << 16 |
         static_cast<std::uint32_t>(p[2]) << 8 | p[3];
}
void put_host(std::uint8_t* p, const HostIpCfg& h) {
  put_ip(p, h.ip);
  lv::le::put16(p + 4, h.host_port);
  lv::le::put16(p + 6, h.lidar_port);
}
HostIpCfg get_host(const std::uint8_t* p) { return {get_ip(p), lv::le::u16(p + 4), lv::le::u16(p + 6)}; }

std::size_t encode(std::uint32_t seq, std::uint16_t cmd, std::uint8_t type, std::span<const std::uint8_t> data,
                   std::span<std::uint8_t> out) {
  lv::CommandFrame f;
  f.seq = seq;
  f.cmd_id = cmd;
  f.cmd_type = type;
  f.sender = lv::kSenderLidar;
  f.data = data;
  return lv::encode_command(f, out);
}

}  // namespace

FakeSensorControl::FakeSensorControl(const FakeSensorIdentity& id, const FakeSensorParams& initial)
    : id_(id), params_(initial) {}

void FakeSensorControl::set_streaming(bool on) {
  params_.work_tgt_mode = params_.cur_work_state = on ? kStateSampling : kStateIdle;
}

std::size_t FakeSensorControl::value_of(std::uint16_t k, std::uint64_t now_ns, std::span<std::uint8_t> out) const {
  const KeySpec* s = find_key(k);
  if (s == nullptr || out.size() < s->len) return 0;
  std::uint8_t* v = out.data();
  std::fill(v, v + s->len, std::uint8_t{0});
  const FakeSensorParams& p = params_;
  switch (k) {
    case key::kPclDataType: v[0] = p.pcl_data_type; break;
    case key::kPatternMode: v[0] = p.pattern_mode; break;
    case key::kLidarIpCfg:
      put_ip(v, id_.ip);
      put_ip(v + 4, id_.netmask);
      put_ip(v + 8, id_.gateway);
      break;
    case key::kStateInfoHostIpCfg: put_host(v, p.push); break;
    case key::kPointHostIpCfg: put_host(v, p.point); break;
    case key::kImuHostIpCfg: put_host(v, p.imu); break;
    case key::kInstallAttitude: std::memcpy(v, p.install_attitude.data(), 24); break;
    case key::kFovCfg0: std::memcpy(v, p.fov_cfg0.data(), 20); break;
    case key::kFovCfg1: std::memcpy(v, p.fov_cfg1.data(), 20); break;
    case key::kFovCfgEn: v[0] = p.fov_cfg_en; break;
    case key::kDetectMode: v[0] = p.detect_mode; break;
    case key::kFuncIoCfg: std::memcpy(v, p.func_io_cfg.data(), 4); break;
    case key::kWorkTgtMode: v[0] = p.work_tgt_mode; break;
    case key::kImuDataEn: v[0] = p.imu_data_en; break;
    case key::kEscMode: v[0] = p.esc_mode; break;
    case key::kSn: std::memcpy(v, id_.sn.data(), 16); break;
    case key::kProductInfo: {
      static constexpr char kInfo[] = "Mid-360 (irbl fake sensor)";
      std::memcpy(v, kInfo, sizeof kInfo);
      break;
    }
    case key::kVersionApp: std::memcpy(v, id_.version_app.data(), 4); break;
    case key::kVersionLoader: std::memcpy(v, id_.version_loader.data(), 4); break;
    case key::kVersionHardware: std::memcpy(v, id_.version_hardware.data(), 4); break;
    case key::kMac: std::memcpy(v, id_.mac.data(), 6); break;
    case key::kCurWorkState: v[0] = p.cur_work_state; break;
    case key::kCoreTemp: lv::le::put32(v, 4000); break;  // 40.00 degC (unit 0.01 degC)
    case key::kPowerUpCnt: lv::le::put32(v, powerup_cnt_); break;
    case key::kLocalTimeNow: lv::le::put64(v, now_ns); break;
    case key::kFwType: v[0] = kFwTypeApplication; break;
    default: break;  // last_sync_time, time_offset, time_sync_type, diag status, hms codes: 0 (no sync, healthy)
  }
  return s->len;
}

std::uint8_t FakeSensorControl::check(std::uint16_t k, std::span<const std::uint8_t> v) const {
  const std::uint8_t b = v.empty() ? 0 : v[0];
  switch (k) {
    case key::kPclDataType: return (b >= 1 && b <= 3) || b == kPclDualReturn ? ret::kSuccess : ret::kOutOfRange;
    case key::kPatternMode: return b <= 2 ? ret::kSuccess : ret::kOutOfRange;
    case key::kWorkTgtMode:
      return b == kStateSampling || b == kStateIdle || b == kStateReady ? ret::kSuccess : ret::kOutOfRange;
    case key::kFovCfgEn: return b <= 3 ? ret::kSuccess : ret::kOutOfRange;
    case key::kDetectMode:
    case key::kImuDataEn:
    case key::kEscMode: return b <= 1 ? ret::kSuccess : ret::kOutOfRange;
    default: return ret::kSuccess;
  }
}

void FakeSensorControl::apply(std::uint16_t k, std::span<const std::uint8_t> v) {
  FakeSensorParams& p = params_;
  switch (k) {
    case key::kPclDataType: p.pcl_data_type = v[0]; break;
    case key::kPatternMode: p.pattern_mode = v[0]; break;
    case key::kLidarIpCfg: break;  // acknowledged; a new address takes effect at a reboot the fake never does
    case key::kStateInfoHostIpCfg: p.push = get_host(v.data()); break;
    case key::kPointHostIpCfg: p.point = get_host(v.data()); break;
    case key::kImuHostIpCfg: p.imu = get_host(v.data()); break;
    case key::kInstallAttitude: std::memcpy(p.install_attitude.data(), v.data(), 24); break;
    case key::kFovCfg0: std::memcpy(p.fov_cfg0.data(), v.data(), 20); break;
    case key::kFovCfg1: std::memcpy(p.fov_cfg1.data(), v.data(), 20); break;
    case key::kFovCfgEn: p.fov_cfg_en = v[0]; break;
    case key::kDetectMode: p.detect_mode = v[0]; break;
    case key::kFuncIoCfg: std::memcpy(p.func_io_cfg.data(), v.data(), 4); break;
    case key::kWorkTgtMode: p.work_tgt_mode = p.cur_work_state = v[0]; break;
    case key::kImuDataEn: p.imu_data_en = v[0]; break;
    case key::kEscMode: p.esc_mode = v[0]; break;
    default: break;
  }
}

// 0x0100 body: key_num u16, rsvd u16, {key u16, length u16, value}. ACK: ret_code u8, error_key u16.
// Every key is checked before any is applied, so a refused request changes nothing.
std::size_t FakeSensorControl::param_config(std::span<const std::uint8_t> body, std::uint8_t* ack) {
  std::uint8_t rc = ret::kSuccess;
  std::uint16_t bad_key = 0;
  const std::size_t n = body.size() >= 4 ? lv::le::u16(body.data()) : 0;
  std::size_t off = 4;
  for (int pass = 0; pass < 2 && rc == ret::kSuccess; ++pass) {
    off = 4;
    if (body.size() < 4) rc = ret::kParamKeyNumErr;
    for (std::size_t i = 0; i < n && rc == ret::kSuccess; ++i) {
      if (off + 4 > body.size()) {
        rc = ret::kParamKeyNumErr;
        break;
      }
      const std::uint16_t k = lv::le::u16(body.data() + off);
      const std::uint16_t len = lv::le::u16(body.data() + off + 2);
      if (off + 4 + len > body.size()) {
        rc = ret::kParamKeyNumErr;
        break;
      }
      const auto v = body.subspan(off + 4, len);
      off += 4u + len;
      if (pass == 1) {
        apply(k, v);
        continue;
      }
      const KeySpec* s = find_key(k);
      rc = s == nullptr ? ret::kParamNotSupport
                        : !s->writable ? ret::kParamReadOnly : s->len != len ? ret::kParamInvalidLen : check(k, v);
      if (rc != ret::kSuccess) bad_key = k;
    }
    if (pass == 0 && rc == ret::kSuccess && off != body.size()) rc = ret::kParamKeyNumErr;  // bytes past key_num items
  }
  if (rc != ret::kSuccess) ++counters_.refused;
  ack[0] = rc;
  lv::le::put16(ack + 1, bad_key);
  return 3;
}

// 0x0101 body: key_num u16, rsvd u16, key u16 [key_num]. ACK: ret_code u8, key_num u16, then
// {key, length, value} for each known key in the order asked (unknown keys are left out).
std::size_t FakeSensorControl::query(std::span<const std::uint8_t> body, std::uint64_t now_ns,
                                     std::span<std::uint8_t> ack) const {
  ack[0] = ret::kSuccess;
  lv::le::put16(ack.data() + 1, 0);
  const std::size_t n = body.size() >= 4 ? lv::le::u16(body.data()) : 0;
  if (body.size() < 4 || body.size() != 4 + 2 * n) {
    ack[0] = ret::kParamKeyNumErr;
    return 3;
  }
  std::size_t off = 3;
  std::uint16_t listed = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint16_t k = lv::le::u16(body.data() + 4 + 2 * i);
    const KeySpec* s = find_key(k);
    if (s == nullptr) continue;
    if (off + 4 + s->len > ack.size()) {  // the ACK would pass 1400 bytes
      ack[0] = ret::kParamInvalidLen;
      lv::le::put16(ack.data() + 1, 0);
      return 3;
    }
    lv::le::put16(ack.data() + off, k);
    lv::le::put16(ack.data() + off + 2, s->len);
    off += 4 + value_of(k, now_ns, ack.subspan(off + 4));
    ++listed;
  }
  lv::le::put16(ack.data() + 1, listed);
  return off;
}

std::size_t FakeSensorControl::handle(std::span<const std::uint8_t> request, std::uint64_t now_ns,
                                      std::span<std::uint8_t> reply) {
  lv::CommandFrame req;
  if (lv::parse_command(request, req) != lv::CommandStatus::kOk || req.cmd_type != lv::kCmdTypeReq ||
      req.sender != lv::kSenderHost) {
    ++counters_.bad_frames;  // includes other hosts' ACKs and our own pushes looping back
    return 0;
  }
  std::array<std::uint8_t, kMaxData> data{};
  std::size_t len = 1;
  switch (req.cmd_id) {
    case lv::kCmdDiscovery:  // ret_code, dev_type, sn[16], lidar_ip[4], cmd_port u16
      ++counters_.discovery;
      data[0] = ret::kSuccess;
      data[1] = kDevTypeMid360;
      std::memcpy(data.data() + 2, id_.sn.data(), 16);
      put_ip(data.data() + 18, id_.ip);
      lv::le::put16(data.data() + 22, id_.cmd_port);
      len = 24;
      break;
    case lv::kCmdParamConfig:
      ++counters_.param_config;
      len = param_config(req.data, data.data());
      break;
    case lv::kCmdQuery:
      ++counters_.query;
      len = query(req.data, now_ns, data);
      break;
    case kCmdReboot:  // accepted; the fake keeps running with its state
      ++counters_.other;
      data[0] = ret::kSuccess;
      break;
    default:
      ++counters_.other;
      data[0] = ret::kFailure;
      break;
  }
  return encode(req.seq, req.cmd_id, lv::kCmdTypeAck, std::span<const std::uint8_t>(data.data(), len), reply);
}

// 0x0102 body: key_num u16, rsvd u16, then {key, length, value} for every key in kKeys.
std::size_t FakeSensorControl::push(std::uint64_t now_ns, std::span<std::uint8_t> out) {
  std::array<std::uint8_t, kMaxData> data{};
  std::size_t off = 4;
  std::uint16_t n = 0;
  for (const KeySpec& s : kKeys) {
    lv::le::put16(data.data() + off, s.key);
    lv::le::put16(data.data() + off + 2, s.len);
    off += 4 + value_of(s.key, now_ns, std::span<std::uint8_t>(data).subspan(off + 4));
    ++n;
  }
  lv::le::put16(data.data(), n);
  ++counters_.pushes;
  return encode(push_seq_++, kCmdPush, lv::kCmdTypeReq, std::span<const std::uint8_t>(data.data(), off), out);
}

}  // namespace irbl::app
