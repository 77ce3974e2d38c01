#include "irbl/hal/replay/livox_pcap_replay.hpp"

#include "irbl/hal/livox/imu_sample.hpp"
#include "irbl/hal/replay/udp_frame.hpp"

namespace irbl::hal::replay {

LivoxPcapReplay::LivoxPcapReplay() : pkt_(std::make_unique<livox::ParsedPacket>()) {}
LivoxPcapReplay::~LivoxPcapReplay() = default;

void LivoxPcapReplay::reset_state() {
  decoder_ = std::make_unique<livox::PacketDecoder>(cfg_.crc);
  deskew_ = cfg_.deskew ? std::make_unique<livox::GyroDeskew>(cfg_.window_ns) : nullptr;
  assembler_ = std::make_unique<livox::FrameAssembler>(cfg_.window_ns, deskew_.get());
  clock_ = CaptureClock{};
  imu_.clear();
  counters_ = ReplayCounters{};
  mapped_ = finished_ = have_first_ = false;
  first_record_ns_ = 0;
  last_frame_ns_ = 0;
  last_imu_ns_ = 0;
  published_seen_ = 0;
}

bool LivoxPcapReplay::open(const LivoxReplayConfig& cfg, std::string* error) {
  cfg_ = cfg;
  reset_state();
  return reader_.open(cfg.path, error);
}

bool LivoxPcapReplay::restart(std::string* error) {
  reset_state();
  return reader_.open(cfg_.path, error);
}

void LivoxPcapReplay::handle(std::int64_t stamp_ns, std::span<const std::uint8_t> frame) {
  ++counters_.records;
  clock_.on_record(stamp_ns);
  UdpEndpoints ep;
  std::span<const std::uint8_t> payload;
  if (parse_udp_frame(frame, ep, payload) != FrameStatus::kOk) {
    ++counters_.not_udp;
    return;
  }
  if (ep.dst_port != cfg_.point_port && ep.dst_port != cfg_.imu_port) {
    ++counters_.other_port;
    return;
  }
  if (cfg_.sensor_ip != 0 && ep.src_ip != cfg_.sensor_ip) {
    ++counters_.foreign_sensor;
    return;
  }
  if (decoder_->decode(payload, *pkt_) != livox::ParseStatus::kOk) {
    ++counters_.rejected;
    return;
  }
  if (!mapped_) {  // sensor clock -> capture clock, fixed at the first accepted packet
    assembler_->set_time_offset(clock_.now_ns() + shift() - static_cast<std::int64_t>(pkt_->header.timestamp_ns));
    mapped_ = true;
  }
  if (pkt_->is_imu()) {
    assembler_->add_imu(pkt_->imu);
    const ImuSample s = livox::to_imu_sample(pkt_->imu, assembler_->time_offset());
    if (imu_.full()) ++counters_.imu_overflow;
    imu_.push_overwrite(s);
    last_imu_ns_.store(s.stamp_ns, std::memory_order_release);
  } else {
    assembler_->add_packet(*pkt_);
  }
  note_published();
}

void LivoxPcapReplay::note_published() {
  if (assembler_->counters().frames_published != published_seen_) {
    published_seen_ = assembler_->counters().frames_published;
    last_frame_ns_.store(clock_.now_ns() + shift(), std::memory_order_release);
  }
}

bool LivoxPcapReplay::pump_one() {
  if (finished_) return false;
  std::int64_t stamp = 0;
  std::span<const std::uint8_t> frame;
  if (!reader_.next(stamp, frame)) {
    assembler_->flush();
    note_published();
    finished_ = true;
    return false;
  }
  if (!have_first_) {
    first_record_ns_ = stamp;
    have_first_ = true;
  }
  handle(stamp, frame);
  return true;
}

bool LivoxPcapReplay::pump_frame() {
  const std::uint64_t before = assembler_->counters().frames_published;
  while (assembler_->counters().frames_published == before) {
    if (!pump_one()) return assembler_->counters().frames_published != before;
  }
  return true;
}

bool LivoxPcapReplay::pump_paced(std::int64_t elapsed_wall_ns, double speed) {
  if (finished_) return false;
  if (!have_first_ && !pump_one()) return false;
  const auto target = first_record_ns_ + static_cast<std::int64_t>(static_cast<double>(elapsed_wall_ns) * speed);
  // The reader has no peek: the record that crosses the target is handled now (<= 1 packet early,
  // ~0.5 ms at the MID-360's 2,083 packets/s).
  while (clock_.now_ns() < target) {
    if (!pump_one()) return false;
  }
  return true;
}

bool LivoxPcapReplay::poll(ImuSample& out) { return imu_.pop(out) == ContainerStatus::kOk; }

}  // namespace irbl::hal::replay
