#include "irbl/hal/linux/livox_receiver.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "irbl/hal/livox/imu_sample.hpp"

namespace irbl::hal::linux_backend {

struct LivoxReceiver::Batch {
  mmsghdr msgs[kBatch];
  iovec iov[kBatch];
  sockaddr_in from[kBatch];
  alignas(cmsghdr) char ctrl[kBatch][CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t))];
  std::uint8_t data[kBatch][kBuf];
};

LivoxReceiver::LivoxReceiver() : batch_(std::make_unique<Batch>()), pkt_(std::make_unique<livox::ParsedPacket>()) {}

LivoxReceiver::~LivoxReceiver() {
  stop();
  if (fd_points_ >= 0) ::close(fd_points_);
  if (fd_imu_ >= 0) ::close(fd_imu_);
}

namespace {
bool is_multicast(std::uint32_t ip) { return (ip >> 28) == 0xE; }

int open_socket(std::uint32_t host_ip, std::uint32_t group, std::uint16_t port, int rcvbuf, std::string* error) {
  if (group != 0 && !is_multicast(group)) {
    if (error) *error = "the multicast group is not in 224.0.0.0/4";
    return -1;
  }
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    if (error) *error = std::string("socket: ") + std::strerror(errno);
    return -1;
  }
  const int one = 1;
  (void)::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  // SO_RCVBUFFORCE (CAP_NET_ADMIN) passes net.core.rmem_max; otherwise the capped SO_RCVBUF.
  if (::setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &rcvbuf, sizeof rcvbuf) != 0)
    (void)::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
  if (::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one) != 0) {
    if (error) *error = std::string("SO_TIMESTAMPNS: ") + std::strerror(errno);
    ::close(fd);
    return -1;
  }
  (void)::setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one);  // kernel drops, counted
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  // A group socket binds the group's address: it takes the group's datagrams and no unicast ones.
  // SO_REUSEADDR (above) lets the other consumers bind the same group and port; each gets a copy.
  a.sin_addr.s_addr = htonl(group != 0 ? group : host_ip);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    if (error) {
      char ip[INET_ADDRSTRLEN];
      ::inet_ntop(AF_INET, &a.sin_addr, ip, sizeof ip);
      *error = std::string("bind ") + ip + ":" + std::to_string(port) + ": " + std::strerror(errno);
    }
    ::close(fd);
    return -1;
  }
  if (group != 0) {
    ip_mreq m{};
    m.imr_multiaddr.s_addr = htonl(group);
    m.imr_interface.s_addr = htonl(host_ip);  // the interface of our address on the LiDAR's network
    if (::setsockopt(fd, IPPROTO_IP, IP_ADD_MEMBERSHIP, &m, sizeof m) != 0) {
      if (error) *error = std::string("joining the multicast group (IP_ADD_MEMBERSHIP): ") + std::strerror(errno);
      ::close(fd);
      return -1;
    }
  }
  return fd;
}
}  // namespace

bool LivoxReceiver::open(const LivoxReceiverConfig& cfg, const Clock& clock, std::string* error) {
  stop();
  cfg_ = cfg;
  clock_ = &clock;
  decoder_ = std::make_unique<livox::PacketDecoder>(cfg.crc);
  deskew_ = cfg.deskew ? std::make_unique<livox::GyroDeskew>(cfg.window_ns) : nullptr;
  assembler_ = std::make_unique<livox::FrameAssembler>(cfg.window_ns, deskew_.get());
  published_seen_ = 0;
  ovfl_points_ = ovfl_imu_ = 0;
  fd_points_ = open_socket(cfg.host_ip, cfg.multicast_group, cfg.point_port, cfg.rcvbuf_bytes, error);
  if (fd_points_ < 0) return false;
  int rcvbuf = 0;
  socklen_t rl = sizeof rcvbuf;
  (void)::getsockopt(fd_points_, SOL_SOCKET, SO_RCVBUF, &rcvbuf, &rl);
  burst_ = BurstCapacity{};
  burst_.rcvbuf_bytes = rcvbuf;
  burst_.datagrams = static_cast<std::size_t>(rcvbuf > 0 ? rcvbuf : 0) / kMinPointDatagramTruesize + 1;
  burst_.datagrams_per_window = point_datagrams_per_window(assembler_->window_ns());
  burst_.frames = (burst_.datagrams + burst_.datagrams_per_window - 1) / burst_.datagrams_per_window + 1 +
                  (kWindowsPerBatch - 1) + 1;
  burst_.pool = livox::FrameAssembler::kPool;
  fd_imu_ = open_socket(cfg.host_ip, cfg.multicast_group, cfg.imu_port, cfg.rcvbuf_bytes, error);
  if (fd_imu_ < 0) {
    ::close(fd_points_);
    fd_points_ = -1;
    return false;
  }
  return true;
}

void LivoxReceiver::handle(const std::uint8_t* data, std::size_t len, std::uint32_t src_ip, std::uint16_t src_port,
                           std::uint16_t want_port, bool truncated) {
  counters_.datagrams.fetch_add(1, std::memory_order_relaxed);
  if (cfg_.sensor_ip != 0 && src_ip != cfg_.sensor_ip) {
    counters_.foreign_sensor.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  if (want_port != 0 && src_port != want_port) {  // e.g. a point packet on the IMU socket, or a stray sender
    counters_.wrong_port.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  if (truncated) {
    counters_.truncated.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  if (decoder_->decode(std::span<const std::uint8_t>(data, len), *pkt_) != livox::ParseStatus::kOk) {
    counters_.rejected.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  // The first packet anchors sensor time to ours. IMU packets follow steps of the sensor clock
  // (PTP or GPS re-sync): the assembler re-anchors the offset and publishes the open frame; an IMU
  // sample stamped off its arrival but not (yet) a step is dropped, never handed on with a stamp
  // that would hide a silent IMU (all counted in the assembler).
  const auto stamp = static_cast<std::int64_t>(pkt_->header.timestamp_ns);
  if (pkt_->is_imu() && cfg_.track_clock_steps) {
    if (!assembler_->check_time(stamp, clock_->now_ns())) return;
  } else {
    assembler_->anchor_time(stamp, clock_->now_ns());
  }
  if (pkt_->is_imu()) {
    assembler_->add_imu(pkt_->imu);
    const ImuSample s = livox::to_imu_sample(pkt_->imu, assembler_->time_offset());
    if (imu_.try_push(s) != ContainerStatus::kOk) counters_.imu_queue_full.fetch_add(1, std::memory_order_relaxed);
    last_imu_ns_.store(s.stamp_ns, std::memory_order_release);
  } else {
    assembler_->add_packet(*pkt_);
    if (assembler_->counters().frames_published != published_seen_) {
      published_seen_ = assembler_->counters().frames_published;
      last_frame_ns_.store(clock_->now_ns(), std::memory_order_release);
    }
  }
}

std::size_t LivoxReceiver::room(bool points) const {
  if (!points) {
    const std::size_t queued = imu_.size_approx();
    return queued < imu_.capacity() ? imu_.capacity() - queued : 0;
  }
  // A batch of up to kBatch (< a window's) point datagrams opens at most one window as time goes
  // on, and one more at a time reset: read one only while two frames beyond the open one are free.
  return assembler_->windows_available() >= kWindowsPerBatch ? static_cast<std::size_t>(kBatch) : 0;
}

int LivoxReceiver::drain(int fd, std::uint16_t want_port, bool points, std::uint32_t& ovfl) {
  int total = 0;
  Batch& b = *batch_;
  for (;;) {
    const std::size_t space = room(points);
    if (space == 0) {  // data may be waiting: it stays in the kernel buffer until the consumer makes room
      pollfd p{fd, POLLIN, 0};
      if (::poll(&p, 1, 0) > 0 && (p.revents & POLLIN)) counters_.held_for_room.fetch_add(1, std::memory_order_relaxed);
      return total;
    }
    const int want = static_cast<int>(space < static_cast<std::size_t>(kBatch) ? space : kBatch);
    for (int i = 0; i < want; ++i) {
      b.iov[i] = {b.data[i], kBuf};
      msghdr& h = b.msgs[i].msg_hdr;
      h = msghdr{};
      h.msg_name = &b.from[i];
      h.msg_namelen = sizeof(sockaddr_in);
      h.msg_iov = &b.iov[i];
      h.msg_iovlen = 1;
      h.msg_control = b.ctrl[i];
      h.msg_controllen = sizeof b.ctrl[i];
      b.msgs[i].msg_len = 0;
    }
    const int n = ::recvmmsg(fd, b.msgs, static_cast<unsigned>(want), MSG_DONTWAIT, nullptr);
    if (n <= 0) return total;  // EAGAIN (drained) or an error: poll again later
    counters_.batches.fetch_add(1, std::memory_order_relaxed);
    for (int i = 0; i < n; ++i) {
      const msghdr& h = b.msgs[i].msg_hdr;
      for (cmsghdr* c = CMSG_FIRSTHDR(&h); c != nullptr; c = CMSG_NXTHDR(const_cast<msghdr*>(&h), c)) {
        if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
          timespec ts;
          std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
          counters_.last_kernel_stamp_ns.store(static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec,
                                               std::memory_order_relaxed);
        } else if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
          std::uint32_t dropped = 0;  // the socket's running total of datagrams dropped when full
          std::memcpy(&dropped, CMSG_DATA(c), sizeof dropped);
          if (dropped != ovfl) {
            counters_.kernel_dropped.fetch_add(static_cast<std::uint32_t>(dropped - ovfl), std::memory_order_relaxed);
            ovfl = dropped;
          }
        }
      }
      handle(b.data[i], b.msgs[i].msg_len, ntohl(b.from[i].sin_addr.s_addr), ntohs(b.from[i].sin_port), want_port,
             (h.msg_flags & MSG_TRUNC) != 0);
    }
    total += n;
    if (n < want) return total;
  }
}

int LivoxReceiver::drain_points() { return drain(fd_points_, cfg_.sensor_point_port, true, ovfl_points_); }

int LivoxReceiver::drain_imu() { return drain(fd_imu_, cfg_.sensor_imu_port, false, ovfl_imu_); }

int LivoxReceiver::poll_once(int timeout_ms) {
  // A socket whose data has nowhere to go (frame pool or IMU queue full) is not waited on: its
  // datagrams stay queued in the kernel until the consumer makes room.
  pollfd p[2] = {{room(true) > 0 ? fd_points_ : -1, POLLIN, 0}, {room(false) > 0 ? fd_imu_ : -1, POLLIN, 0}};
  if (::poll(p, 2, timeout_ms) <= 0) return 0;
  int n = 0;
  if (p[1].revents & POLLIN) n += drain_imu();  // IMU first: de-skew wants it before the frame closes
  if (p[0].revents & POLLIN) n += drain_points();
  return n;
}

int LivoxReceiver::drain_all() { return drain_imu() + drain_points(); }

void LivoxReceiver::run() {
  if (cfg_.batch_period_ns <= 0) {
    while (running_.load(std::memory_order_acquire)) (void)poll_once(cfg_.poll_timeout_ms);
    return;
  }
  timespec next;
  ::clock_gettime(CLOCK_MONOTONIC, &next);
  while (running_.load(std::memory_order_acquire)) {
    (void)drain_all();
    next.tv_nsec += cfg_.batch_period_ns;
    while (next.tv_nsec >= 1'000'000'000) {
      next.tv_nsec -= 1'000'000'000;
      ++next.tv_sec;
    }
    (void)::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
  }
}

void LivoxReceiver::start() {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this] { run(); });
}

void LivoxReceiver::stop() {
  if (running_.exchange(false) && thread_.joinable()) thread_.join();
  if (assembler_) assembler_->flush();
}

const LidarFrame* LivoxReceiver::acquire_frame() { return assembler_->acquire_frame(); }
const LidarFrame* LivoxReceiver::acquire_next_frame() { return assembler_->acquire_next_frame(); }

}  // namespace irbl::hal::linux_backend
