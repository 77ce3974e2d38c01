#pragma once
// Live MID-360 receiver: non-blocking UDP sockets bound to the host address and the
// point/IMU ports (fact sheet A1), recvmmsg batches, kernel receive stamps (SO_TIMESTAMPNS),
// datagrams accepted only from the configured sensor address and, per socket, the sensor's point
// (56300) or IMU (56400) source port as Livox-SDK2 does (others counted per cause and dropped), then
// the same hal/livox parser and frame assembler as the replay. Runs its own I/O thread; frames go
// to the RT side through the assembler's fixed pool and SPSC queues, IMU samples through an
// SpscQueue. After open() nothing allocates.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include "irbl/hal/clock.hpp"
#include "irbl/hal/imu_source.hpp"
#include "irbl/hal/lidar_source.hpp"
#include "irbl/hal/livox/frame_assembler.hpp"
#include "irbl/hal/livox/packet_parser.hpp"
#include "irbl/hal/livox/protocol.hpp"
#include "irbl/support/spsc_queue.hpp"

namespace irbl::hal::linux_backend {

struct LivoxReceiverConfig {
  std::uint32_t host_ip = 0;         ///< bind address, host order; 0 = any
  std::uint16_t point_port = 56301;  ///< A1 host point-cloud port
  std::uint16_t imu_port = 56401;    ///< A1 host IMU port
  std::uint32_t sensor_ip = 0;       ///< accepted source, host order; 0 = any
  /// A group in 224.0.0.0/4 (host order) the sensor streams to, so that several consumers (the
  /// odometry's driver and this one) get every datagram: both sockets bind group:port and join it
  /// on host_ip's interface, as Livox-SDK2 does with its multicast_ip. 0 = unicast to host_ip.
  std::uint32_t multicast_group = 0;
  /// Accepted source ports on the point / IMU socket (A1 LiDAR side); 0 = any.
  std::uint16_t sensor_point_port = livox::kLidarPointPort;
  std::uint16_t sensor_imu_port = livox::kLidarImuPort;
  livox::CrcMode crc = livox::CrcMode::kAllowZero;
  std::int64_t window_ns = 100'000'000;
  bool deskew = false;
  int rcvbuf_bytes = 4 << 20;        ///< SO_RCVBUF request (the kernel doubles it: 3,641 point datagrams, ~1.7 s of MID-360 traffic)
  int poll_timeout_ms = 20;          ///< I/O thread wake-up when idle (stop latency)
  /// > 0: the I/O thread wakes on this period and drains whatever queued (recvmmsg batches of
  /// ~period x 2,083 packets/s) instead of waking per datagram: fewer syscalls per packet, at
  /// most one period of added latency (5 ms against 100 ms frames).
  std::int64_t batch_period_ns = 5'000'000;
  /// Follow steps of the sensor clock (a PTP or GPS re-sync), seen on the IMU stream, whose socket
  /// is drained as it comes (point reads wait for frame room, so their arrival says nothing of
  /// their stamp): re-anchor, and drop the IMU samples stamped off their arrival meanwhile. Off:
  /// the first packet anchors the offset for good (a replay faster than real time, whose stamps
  /// cannot follow our clock).
  bool track_clock_steps = true;
};

/// Kernel memory one 1380-byte point datagram charges to its socket's buffer (skb truesize: a
/// 2 KiB head plus struct sk_buff), measured with SO_MEMINFO on loopback and on a veth pair; NIC
/// drivers charge as much or more. So a buffer of B bytes holds at most B / 2304 + 1 of them.
inline constexpr std::size_t kMinPointDatagramTruesize = 2304;
/// Fewest point datagrams the sensor sends per window (single return: 200,000 points/s in
/// 96-point packets, fact sheet A4 "Derived"; dual return sends twice as many).
constexpr std::size_t point_datagrams_per_window(std::int64_t window_ns) {
  const auto n = static_cast<std::size_t>(200'000 * window_ns / 1'000'000'000 / static_cast<std::int64_t>(livox::kPointsPerPacket));
  return n > 0 ? n : 1;
}

/// How a burst the point socket's buffer can hold compares with the frame pool.
struct BurstCapacity {
  int rcvbuf_bytes = 0;                ///< SO_RCVBUF as the kernel set it (twice the request)
  std::size_t datagrams = 0;           ///< point datagrams that buffer holds at most
  std::size_t datagrams_per_window = 0;
  /// Frames that burst needs to be read in one drain: the windows it spans (+1 at its start), the
  /// two kept free while reading (kWindowsPerBatch), +1 the consumer holds.
  std::size_t frames = 0;
  std::size_t pool = 0;                ///< cap::kLidarFramePool
};

struct ReceiverCounters {
  std::atomic<std::uint64_t> datagrams{0};
  std::atomic<std::uint64_t> batches{0};          ///< recvmmsg calls that returned data
  std::atomic<std::uint64_t> foreign_sensor{0};   ///< from another source address
  std::atomic<std::uint64_t> wrong_port{0};       ///< sensor's address, not its point/IMU source port
  std::atomic<std::uint64_t> truncated{0};        ///< larger than the receive buffer (MSG_TRUNC)
  std::atomic<std::uint64_t> rejected{0};         ///< by the parser
  std::atomic<std::uint64_t> imu_queue_full{0};
  /// Datagrams the kernel dropped because a socket buffer was full (SO_RXQ_OVFL; reported with
  /// the next datagram that arrives on that socket).
  std::atomic<std::uint64_t> kernel_dropped{0};
  /// Drain calls that left datagrams queued because the frame pool (points) or the IMU queue had
  /// no room: the kernel buffer holds them until the consumer releases frames / pops samples.
  std::atomic<std::uint64_t> held_for_room{0};
  std::atomic<std::int64_t> last_kernel_stamp_ns{0};  ///< CLOCK_REALTIME of the last datagram
};

class LivoxReceiver final : public LidarSource, public ImuSource {
 public:
  LivoxReceiver();
  ~LivoxReceiver() override;
  LivoxReceiver(const LivoxReceiver&) = delete;
  LivoxReceiver& operator=(const LivoxReceiver&) = delete;

  /// Creates and binds the sockets; false + *error (with errno text) on failure. `clock` maps
  /// sensor time onto the HAL clock (offset fixed at the first accepted packet).
  bool open(const LivoxReceiverConfig& cfg, const Clock& clock, std::string* error);
  /// Starts the I/O thread (or call poll_once() yourself from one thread instead).
  void start();
  /// Stops the thread and publishes the open frame.
  void stop();
  /// Drains both sockets once (recvmmsg until EAGAIN), waiting up to timeout_ms for the first
  /// datagram. Returns datagrams handled. Producer side: one thread only.
  int poll_once(int timeout_ms);
  /// Drains both sockets without waiting. Returns datagrams handled. Reads point datagrams only
  /// while the frame pool can take the windows they may open, and IMU ones while the IMU queue
  /// has room: the rest waits in the kernel buffer, so nothing the kernel delivered is dropped
  /// for lack of a buffer, and a consumer that keeps up gets all of it.
  int drain_all();
  void flush() { assembler_->flush(); }

  // LidarSource (consumer side)
  const LidarFrame* acquire_frame() override;
  const LidarFrame* acquire_next_frame();
  void release_frame(const LidarFrame* f) override { assembler_->release_frame(f); }
  [[nodiscard]] std::int64_t last_frame_ns() const override { return last_frame_ns_.load(std::memory_order_acquire); }
  // ImuSource (consumer side)
  bool poll(ImuSample& out) override { return imu_.try_pop(out) == ContainerStatus::kOk; }
  [[nodiscard]] std::int64_t last_sample_ns() const override { return last_imu_ns_.load(std::memory_order_acquire); }

  [[nodiscard]] const ReceiverCounters& counters() const { return counters_; }
  /// Valid after open().
  [[nodiscard]] const BurstCapacity& burst() const { return burst_; }
  /// Parser/assembler counters: read them after stop() (written by the I/O thread).
  [[nodiscard]] const livox::ParserCounters& decoder() const { return decoder_->counters(); }
  [[nodiscard]] const livox::AssemblerCounters& assembler() const { return assembler_->counters(); }

 private:
  static constexpr int kBatch = 32;
  static constexpr std::size_t kBuf = 2048;  // > 1380 (A2 largest packet); bigger ones are truncated
  void handle(const std::uint8_t* data, std::size_t len, std::uint32_t src_ip, std::uint16_t src_port,
              std::uint16_t want_port, bool truncated);
  /// Frames the pool must have (open one included) before a batch of point datagrams is read.
  static constexpr std::size_t kWindowsPerBatch = 3;
  [[nodiscard]] std::size_t room(bool points) const;  ///< datagrams the next read may take (0: none)
  int drain(int fd, std::uint16_t want_port, bool points, std::uint32_t& ovfl);
  int drain_points();
  int drain_imu();
  void run();

  LivoxReceiverConfig cfg_;
  const Clock* clock_ = nullptr;
  int fd_points_ = -1, fd_imu_ = -1;
  struct Batch;
  std::unique_ptr<Batch> batch_;
  std::unique_ptr<livox::PacketDecoder> decoder_;
  std::unique_ptr<livox::GyroDeskew> deskew_;
  std::unique_ptr<livox::FrameAssembler> assembler_;
  std::unique_ptr<livox::ParsedPacket> pkt_;
  SpscQueue<ImuSample, 256> imu_;
  ReceiverCounters counters_;
  BurstCapacity burst_;
  std::uint32_t ovfl_points_ = 0, ovfl_imu_ = 0;  // last SO_RXQ_OVFL totals per socket
  std::uint64_t published_seen_ = 0;
  std::atomic<std::int64_t> last_frame_ns_{0}, last_imu_ns_{0};
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace irbl::hal::linux_backend
