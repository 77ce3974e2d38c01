#include "irbl/hal/linux/socketcan_transport.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

namespace irbl::hal {

SocketCanTransport::SocketCanTransport(const char* iface, std::span<const SocketCanFilter> filters, bool recv_own)
    : recv_own_(recv_own) {
  std::strncpy(iface_.data(), iface, iface_.size() - 1);
  for (const SocketCanFilter& f : filters) {
    if (filter_count_ == kMaxFilters) break;
    filters_[filter_count_++] = f;
  }
}

SocketCanTransport::~SocketCanTransport() {
  close();
  if (ctl_fd_ >= 0) ::close(ctl_fd_);
}

bool SocketCanTransport::kernel_has_can() {
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) return errno != EAFNOSUPPORT && errno != EPROTONOSUPPORT;
  ::close(fd);
  return true;
}

CanIoStatus SocketCanTransport::classify(int err) {
  last_errno_ = err;
  if (err == EAGAIN || err == EWOULDBLOCK || err == ENOBUFS) return CanIoStatus::kWouldBlock;
  if (err == ENETDOWN || err == ENODEV || err == ENXIO) return CanIoStatus::kDown;
  return CanIoStatus::kError;
}

CanIoStatus SocketCanTransport::open() {
  close();
  const unsigned idx = if_nametoindex(iface_.data());
  if (idx == 0) return classify(ENODEV);
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) {
    const int e = errno;
    return classify(e);
  }
  // Kernel filters: only what the bus consumes reaches user space (can.rst "RAW socket option
  // CAN_RAW_FILTER"; spec sec. C).
  std::array<can_filter, kMaxFilters> kf{};
  for (std::size_t i = 0; i < filter_count_; ++i) {
    kf[i].can_id = (filters_[i].id & CAN_EFF_MASK) | CAN_EFF_FLAG;
    kf[i].can_mask = (filters_[i].mask & CAN_EFF_MASK) | CAN_EFF_FLAG | CAN_RTR_FLAG;
  }
  const can_err_mask_t err_mask = CAN_ERR_TX_TIMEOUT | CAN_ERR_CRTL | CAN_ERR_BUSOFF | CAN_ERR_RESTARTED;
  const int own = recv_own_ ? 1 : 0;
  const int rcvbuf = 1 << 18;  // bursts of Status from several ESCs between two polls
  const bool ok =
      (filter_count_ == 0 ||
       ::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, kf.data(), static_cast<socklen_t>(sizeof(can_filter) * filter_count_)) == 0) &&
      ::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) == 0 &&
      ::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &own, sizeof own) == 0 &&
      ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf) == 0;
  if (!ok) {
    const int e = errno;
    close();
    return classify(e);
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(idx);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const int e = errno;
    close();
    return classify(e);
  }
  return CanIoStatus::kOk;
}

void SocketCanTransport::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool SocketCanTransport::link_up() {
  if (ctl_fd_ < 0) ctl_fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (ctl_fd_ < 0) return false;
  ifreq ifr{};
  std::memcpy(ifr.ifr_name, iface_.data(), sizeof ifr.ifr_name < iface_.size() ? sizeof ifr.ifr_name : iface_.size());
  if (::ioctl(ctl_fd_, SIOCGIFFLAGS, &ifr) != 0) {
    last_errno_ = errno;
    return false;
  }
  return (ifr.ifr_flags & IFF_UP) != 0;
}

CanIoStatus SocketCanTransport::write(const CanFrame& f) {
  if (fd_ < 0) return CanIoStatus::kDown;
  can_frame cf{};
  cf.can_id = f.extended() ? ((f.id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (f.id & CAN_SFF_MASK);
  if (f.remote()) cf.can_id |= CAN_RTR_FLAG;
  cf.can_dlc = f.len > 8 ? 8 : f.len;
  std::memcpy(cf.data, f.data.data(), cf.can_dlc);
  const ssize_t n = ::write(fd_, &cf, sizeof cf);
  if (n == static_cast<ssize_t>(sizeof cf)) return CanIoStatus::kOk;
  if (n >= 0) return classify(EIO);
  const int e = errno;
  return classify(e);
}

CanIoStatus SocketCanTransport::read(CanRxEvent& ev) {
  if (fd_ < 0) return CanIoStatus::kDown;
  can_frame cf{};
  iovec iov{&cf, sizeof cf};
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
  if (n < 0) {
    const int e = errno;
    return classify(e);
  }
  if (n != static_cast<ssize_t>(sizeof cf)) return classify(EIO);
  if ((cf.can_id & CAN_ERR_FLAG) != 0) {
    // Error frame classes: linux/can/error.h (controller state in data[1]).
    ev.kind = CanRxEvent::Kind::kBusError;
    ev.errors.tx_timeout = (cf.can_id & CAN_ERR_TX_TIMEOUT) != 0;
    ev.errors.bus_off = (cf.can_id & CAN_ERR_BUSOFF) != 0;
    ev.errors.restarted = (cf.can_id & CAN_ERR_RESTARTED) != 0;
    ev.errors.error_passive = (cf.can_id & CAN_ERR_CRTL) != 0 &&
                              (cf.data[1] & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0;
    return CanIoStatus::kOk;
  }
  ev.kind = (msg.msg_flags & MSG_CONFIRM) != 0 ? CanRxEvent::Kind::kTxConfirm : CanRxEvent::Kind::kFrame;
  CanFrame& f = ev.frame;
  f = CanFrame{};
  f.stamp_ns = now_ns();
  const bool eff = (cf.can_id & CAN_EFF_FLAG) != 0;
  f.id = eff ? (cf.can_id & CAN_EFF_MASK) : (cf.can_id & CAN_SFF_MASK);
  f.flags = static_cast<std::uint8_t>((eff ? CanFrame::kExtended : 0) | ((cf.can_id & CAN_RTR_FLAG) != 0 ? CanFrame::kRemote : 0));
  f.len = cf.can_dlc > 8 ? 8 : cf.can_dlc;
  std::memcpy(f.data.data(), cf.data, f.len);
  return CanIoStatus::kOk;
}

std::int64_t SocketCanTransport::now_ns() const {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace irbl::hal
