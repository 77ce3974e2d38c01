#pragma once
// SocketCAN CAN_RAW transport (Linux Documentation/networking/can.rst; spec sec. C): non-blocking
// socket bound to one interface, kernel filters for the IDs we consume (CAN_RAW_FILTER, exact
// 29-bit IDs use CAN_EFF_FLAG|CAN_RTR_FLAG in the mask), error frames for bus-off,
// error-passive, TX timeout and restart (CAN_RAW_ERR_FILTER), our own frames echoed back as TX
// confirmations (CAN_RAW_RECV_OWN_MSGS; recvmsg flags MSG_CONFIRM). EAGAIN/ENOBUFS on write =
// kWouldBlock ("not transmitted, retry", as ArduPilot's CANSocketIface); ENETDOWN/ENODEV/ENXIO =
// kDown. The link state comes from SIOCGIFFLAGS (IFF_UP).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "irbl/hal/linux/can_transport.hpp"

namespace irbl::hal {

struct SocketCanFilter {
  std::uint32_t id = 0;    ///< 29-bit
  std::uint32_t mask = 0;  ///< 29-bit; EFF and RTR are added so only 29-bit data frames match
};

class SocketCanTransport final : public CanTransport {
 public:
  static constexpr std::size_t kMaxFilters = 8;
  /// `iface` e.g. "vcan0" (copied); filters: empty = receive everything.
  SocketCanTransport(const char* iface, std::span<const SocketCanFilter> filters, bool recv_own = true);
  ~SocketCanTransport() override;
  SocketCanTransport(const SocketCanTransport&) = delete;
  SocketCanTransport& operator=(const SocketCanTransport&) = delete;

  CanIoStatus open() override;
  void close() override;
  [[nodiscard]] bool is_open() const override { return fd_ >= 0; }
  [[nodiscard]] bool link_up() override;
  CanIoStatus write(const CanFrame& f) override;
  CanIoStatus read(CanRxEvent& ev) override;
  [[nodiscard]] std::int64_t now_ns() const override;
  /// errno of the last failed call (e.g. EAFNOSUPPORT: the kernel has no CAN).
  [[nodiscard]] int last_errno() const { return last_errno_; }
  /// The socket, for poll(2) in an I/O loop (-1 while closed).
  [[nodiscard]] int fd() const { return fd_; }
  /// Whether this kernel has PF_CAN at all (socket() does not fail with EAFNOSUPPORT).
  static bool kernel_has_can();

 private:
  CanIoStatus classify(int err);
  std::array<char, 16> iface_{};
  std::array<SocketCanFilter, kMaxFilters> filters_{};
  std::size_t filter_count_ = 0;
  bool recv_own_ = true;
  int fd_ = -1;
  int ctl_fd_ = -1;  // for SIOCGIFFLAGS while the CAN socket is closed
  int last_errno_ = 0;
};

}  // namespace irbl::hal
