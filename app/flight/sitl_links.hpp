#pragma once
// The SITL's sensor links on the real wire path, with injectable faults: each rendered LiDAR frame
// travels as MID-360 point datagrams through the Livox decoder and frame assembler the linux
// receiver uses (hal/livox), and each odometry sample as an odometry datagram through the codec
// and stream check of the UDP odometry source (hal/odometry_udp). So packet loss, bursts,
// reordering, duplicates, bad CRCs, NaN, jumps, stale stamps, clock steps and rate drops meet the
// code that meets them on the robot, and its counters.
//
// Threads: send() runs on one producer (the LiDAR or physics tick); the fault setters may be
// called from another thread (atomics); the assembler's consumer side is the map group.
#include <array>
#include <atomic>
#include <cstdint>

#include "irbl/geometry/types.hpp"
#include "irbl/hal/livox/frame_assembler.hpp"
#include "irbl/hal/livox/packet_parser.hpp"
#include "irbl/hal/odometry_source.hpp"
#include "irbl/hal/odometry_udp/odometry_stream_check.hpp"
#include "irbl/models/lidar_sim.hpp"
#include "irbl/models/sim_rng.hpp"

namespace irbl::app {

/// Per-datagram fault rates (0..1) of a link.
struct LinkFaultCounters {
  std::uint64_t sent = 0;        ///< datagrams the sensor sent
  std::uint64_t lost = 0;        ///< dropped by the loss and burst faults
  std::uint64_t duplicated = 0;
  std::uint64_t reordered = 0;
  std::uint64_t corrupted = 0;
};

class SitlLidarLink {
 public:
  /// Burst loss drops this many consecutive datagrams at a time.
  static constexpr int kBurstLength = 20;

  explicit SitlLidarLink(std::uint64_t seed) : rng_(seed ^ 0x71d3a9c5ULL) {}

  /// One rendered frame (sensor-frame points, per-point times) as datagrams, through the faults,
  /// into the decoder and the assembler; the frame is published at its end (flush).
  void send(const models::LidarScan& scan);

  void set_loss(double rate) { loss_.store(rate); }
  void set_burst(double rate) { burst_.store(rate); }  ///< long-run fraction lost in bursts
  void set_reorder(double rate) { reorder_.store(rate); }
  void set_duplicate(double rate) { duplicate_.store(rate); }
  void set_corrupt(double rate) { corrupt_.store(rate); }
  /// The sensor's clock is off by this much from now on (a time-source step: + forward).
  void set_clock_step(double seconds) { clock_step_ns_.store(static_cast<std::int64_t>(seconds * 1e9)); }

  hal::livox::FrameAssembler& assembler() { return assembler_; }
  [[nodiscard]] const hal::livox::AssemblerCounters& assembler_counters() const { return assembler_.counters(); }
  [[nodiscard]] const hal::livox::ParserCounters& decoder() const { return decoder_.counters(); }
  [[nodiscard]] const LinkFaultCounters& faults() const { return counters_; }

 private:
  void deliver(const std::uint8_t* data, std::size_t size, std::int64_t arrival_ns);

  hal::livox::PacketDecoder decoder_{hal::livox::CrcMode::kRequire};
  hal::livox::FrameAssembler assembler_;
  hal::livox::ParsedPacket parsed_;
  models::SimRng rng_;
  std::atomic<double> loss_{0.0}, burst_{0.0}, reorder_{0.0}, duplicate_{0.0}, corrupt_{0.0};
  std::atomic<std::int64_t> clock_step_ns_{0};
  int burst_left_ = 0;
  std::uint8_t frame_cnt_ = 0;
  LinkFaultCounters counters_;
};

class SitlOdometryLink {
 public:
  explicit SitlOdometryLink(std::uint64_t seed) : rng_(seed ^ 0x2c4b6d8fULL) {}

  /// One odometry sample at `now`: through the faults, the codec and the stream check. True and
  /// `out` set when the flight may use it.
  bool send(const hal::OdometrySample& s, std::int64_t now, hal::OdometrySample& out);

  void set_nan(bool on) { nan_.store(on); }
  /// The estimate jumps by this much (and stays there) while on.
  void set_jump(double metres) { jump_.store(metres); }
  /// Stamps this old (s) at arrival.
  void set_stale(double seconds) { stale_s_.store(seconds); }
  /// At most this rate (Hz; 0: every sample).
  void set_rate(double hz) { rate_hz_.store(hz); }
  void set_corrupt(double rate) { corrupt_.store(rate); }
  void set_duplicate(double rate) { duplicate_.store(rate); }
  /// The sender's clock is off by this much from now on (a time-source step: + forward).
  void set_clock_step(double seconds) { clock_step_ns_.store(static_cast<std::int64_t>(seconds * 1e9)); }

  [[nodiscard]] const hal::odometry_udp::OdometryStreamCheck& stream() const { return check_; }
  /// The failsafe's integrity faults: NaN, impossible values, jumps (as the linux backend counts).
  [[nodiscard]] std::uint64_t integrity_faults() const { return integrity_.load(); }
  [[nodiscard]] const LinkFaultCounters& faults() const { return counters_; }

 private:
  bool deliver(const std::uint8_t* data, std::size_t size, std::int64_t now, hal::OdometrySample& out);

  hal::odometry_udp::OdometryStreamCheck check_;
  models::SimRng rng_;
  std::atomic<bool> nan_{false};
  std::atomic<double> jump_{0.0}, stale_s_{0.0}, rate_hz_{0.0}, corrupt_{0.0}, duplicate_{0.0};
  std::atomic<std::int64_t> clock_step_ns_{0};
  std::atomic<std::uint64_t> integrity_{0};
  std::uint32_t sequence_ = 0;
  std::int64_t last_sent_ns_ = 0;
  LinkFaultCounters counters_;
};

}  // namespace irbl::app
