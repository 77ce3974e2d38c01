#pragma once
// MID-360 capture replay: reads a pcap (libpcap), unwraps Ethernet/IPv4/UDP, and feeds the very
// parser (hal/livox PacketDecoder) and frame assembler the live receiver uses. Time comes from
// the capture (CaptureClock); frame and IMU stamps are mapped onto it (record time of the first
// accepted packet minus its sensor timestamp). Pumped by the caller, either as fast as possible
// (pump_one / pump_frame) or paced against elapsed wall time at any speed (pump_paced).
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "irbl/hal/imu_source.hpp"
#include "irbl/hal/lidar_source.hpp"
#include "irbl/hal/livox/frame_assembler.hpp"
#include "irbl/hal/livox/packet_parser.hpp"
#include "irbl/hal/replay/capture_clock.hpp"
#include "irbl/hal/replay/pcap_file.hpp"
#include "irbl/support/ring_buffer.hpp"

namespace irbl::hal::replay {

struct LivoxReplayConfig {
  std::string path;
  std::uint32_t sensor_ip = 0;     ///< accept only this source (host order); 0 = any
  std::uint16_t point_port = 56301;  ///< destination ports (fact sheet A1 host defaults)
  std::uint16_t imu_port = 56401;
  livox::CrcMode crc = livox::CrcMode::kAllowZero;
  std::int64_t window_ns = 100'000'000;
  bool deskew = false;             ///< gyro de-skew (livox::GyroDeskew) on every frame
};

struct ReplayCounters {
  std::uint64_t records = 0;
  std::uint64_t not_udp = 0;        ///< not Ethernet/IPv4/UDP, fragments, bad IP checksum
  std::uint64_t other_port = 0;     ///< UDP to a port we do not listen on
  std::uint64_t foreign_sensor = 0; ///< from another source address
  std::uint64_t rejected = 0;       ///< by the MID-360 parser (details in decoder())
  std::uint64_t imu_overflow = 0;   ///< IMU samples not polled in time
};

class LivoxPcapReplay final : public LidarSource, public ImuSource {
 public:
  LivoxPcapReplay();
  ~LivoxPcapReplay() override;
  bool open(const LivoxReplayConfig& cfg, std::string* error);
  /// Back to the start of the capture with fresh parser/assembler state (same frames again).
  bool restart(std::string* error);

  /// One pcap record. false at the end of the capture (the open frame is then flushed once).
  bool pump_one();
  /// Records until a frame is complete (or the end). false when the capture is exhausted.
  bool pump_frame();
  /// Records whose capture time is <= first record + elapsed_wall_ns * speed. false at the end.
  bool pump_paced(std::int64_t elapsed_wall_ns, double speed);

  // LidarSource
  const LidarFrame* acquire_frame() override { return assembler_->acquire_frame(); }
  /// Oldest complete frame (replays that must see every frame).
  const LidarFrame* acquire_next_frame() { return assembler_->acquire_next_frame(); }
  void release_frame(const LidarFrame* f) override { assembler_->release_frame(f); }
  [[nodiscard]] std::int64_t last_frame_ns() const override { return last_frame_ns_.load(std::memory_order_acquire); }
  // ImuSource
  bool poll(ImuSample& out) override;
  [[nodiscard]] std::int64_t last_sample_ns() const override { return last_imu_ns_.load(std::memory_order_acquire); }

  /// Publish stamps on another clock: the capture's first record is mapped to `hal_start_ns`
  /// (e.g. the flight binary's monotonic clock when a 1x replay starts). Call before pumping.
  void map_first_record_to(std::int64_t hal_start_ns) {
    hal_start_ns_ = hal_start_ns;
    hal_map_ = true;
  }
  [[nodiscard]] const CaptureClock& clock() const { return clock_; }
  [[nodiscard]] const livox::ParserCounters& decoder() const { return decoder_->counters(); }
  [[nodiscard]] const livox::AssemblerCounters& assembler() const { return assembler_->counters(); }
  [[nodiscard]] const ReplayCounters& counters() const { return counters_; }
  [[nodiscard]] bool finished() const { return finished_; }

 private:
  void handle(std::int64_t stamp_ns, std::span<const std::uint8_t> frame);
  [[nodiscard]] std::int64_t shift() const { return hal_map_ ? hal_start_ns_ - first_record_ns_ : 0; }
  void note_published();
  void reset_state();

  LivoxReplayConfig cfg_;
  PcapReader reader_;
  CaptureClock clock_;
  std::unique_ptr<livox::PacketDecoder> decoder_;
  std::unique_ptr<livox::GyroDeskew> deskew_;
  std::unique_ptr<livox::FrameAssembler> assembler_;
  std::unique_ptr<livox::ParsedPacket> pkt_;
  RingBuffer<ImuSample, 256> imu_;
  ReplayCounters counters_{};
  bool mapped_ = false, finished_ = false;
  std::int64_t first_record_ns_ = 0;
  bool have_first_ = false;
  std::int64_t hal_start_ns_ = 0;
  bool hal_map_ = false;
  // Read by other threads (the executive's LiDAR watchdog) while the pump thread writes them.
  std::atomic<std::int64_t> last_frame_ns_{0}, last_imu_ns_{0};
  std::uint64_t published_seen_ = 0;
};

}  // namespace irbl::hal::replay
