// SocketCAN transport on a real kernel (LABEL socketcan): runs in the VM rig (hil/vm), where
// vcan0 exists. On a kernel without CAN (this build host: socket(PF_CAN) = EAFNOSUPPORT) every test
// skips with a loud message.
#include <gtest/gtest.h>
#include <net/if.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "irbl/hal/linux/socketcan_transport.hpp"

namespace irbl::hal {
namespace {

constexpr const char* kIface = "vcan0";

void require_vcan() {
  if (!SocketCanTransport::kernel_has_can())
    GTEST_SKIP() << "\n*** SKIPPED: this kernel has no PF_CAN (EAFNOSUPPORT). The SocketCAN tests run in the VM rig:\n"
                    "***   hil/vm/vm-run.sh --arch x86_64 --script hil/vm/socketcan-tests.sh   (make test-vm)\n";
  if (if_nametoindex(kIface) == 0)
    GTEST_SKIP() << "\n*** SKIPPED: no " << kIface << " (ip link add dev vcan0 type vcan && ip link set vcan0 up)\n";
}

// GTEST_SKIP only leaves the function it is in: leave the test too.
#define REQUIRE_VCAN()                             \
  do {                                             \
    require_vcan();                                \
    if (::testing::Test::IsSkipped()) return;      \
  } while (0)

bool read_one(SocketCanTransport& t, CanRxEvent& ev) {
  for (int i = 0; i < 1000; ++i) {
    if (t.read(ev) == CanIoStatus::kOk) return true;
    std::this_thread::yield();
  }
  return false;
}

CanFrame frame(std::uint32_t id, std::uint8_t b0) {
  CanFrame f;
  f.id = id;
  f.len = 3;
  f.data = {b0, 0x22, 0xC0};
  return f;
}

TEST(SocketCan, FiltersAndOwnEcho) {
  REQUIRE_VCAN();
  const std::array<SocketCanFilter, 1> status_only{SocketCanFilter{1034U << 8, (0xFFFFU << 8) | 0x80U}};
  SocketCanTransport rx(kIface, status_only, false);
  SocketCanTransport tx(kIface, {}, true);
  ASSERT_EQ(rx.open(), CanIoStatus::kOk);
  ASSERT_EQ(tx.open(), CanIoStatus::kOk);
  ASSERT_TRUE(rx.link_up());
  // A RawCommand frame does not pass rx's kernel filter; a Status frame does.
  ASSERT_EQ(tx.write(frame(0x1004060A, 1)), CanIoStatus::kOk);
  ASSERT_EQ(tx.write(frame(0x10040A14, 2)), CanIoStatus::kOk);
  CanRxEvent ev;
  ASSERT_TRUE(read_one(rx, ev));
  EXPECT_EQ(ev.kind, CanRxEvent::Kind::kFrame);
  EXPECT_EQ(ev.frame.id, 0x10040A14U);
  EXPECT_TRUE(ev.frame.same_frame(frame(0x10040A14, 2)));
  EXPECT_EQ(rx.read(ev), CanIoStatus::kWouldBlock);
  // The writer gets both of its frames back, flagged MSG_CONFIRM (CAN_RAW_RECV_OWN_MSGS).
  ASSERT_TRUE(read_one(tx, ev));
  EXPECT_EQ(ev.kind, CanRxEvent::Kind::kTxConfirm);
  EXPECT_EQ(ev.frame.id, 0x1004060AU);
  ASSERT_TRUE(read_one(tx, ev));
  EXPECT_EQ(ev.kind, CanRxEvent::Kind::kTxConfirm);
  EXPECT_EQ(ev.frame.id, 0x10040A14U);
}

TEST(SocketCan, StandardAndRemoteFramesPassUnfiltered) {
  REQUIRE_VCAN();
  SocketCanTransport a(kIface, {}, false), b(kIface, {}, false);
  ASSERT_EQ(a.open(), CanIoStatus::kOk);
  ASSERT_EQ(b.open(), CanIoStatus::kOk);
  CanFrame s;
  s.flags = 0;
  s.id = 0x123;
  s.len = 2;
  s.data = {0xDE, 0xAD};
  ASSERT_EQ(a.write(s), CanIoStatus::kOk);
  CanRxEvent ev;
  ASSERT_TRUE(read_one(b, ev));
  EXPECT_TRUE(ev.frame.same_frame(s));
}

TEST(SocketCan, InterfaceDownIsReportedThenReopened) {
  REQUIRE_VCAN();
  SocketCanTransport t(kIface, {}, true);
  ASSERT_EQ(t.open(), CanIoStatus::kOk);
  ASSERT_EQ(std::system("ip link set vcan0 down"), 0);
  EXPECT_FALSE(t.link_up());
  // The kernel reports ENETDOWN once through sk_err (to whichever call comes first: read here);
  // writes then fail on the interface's IFF_UP check (net/can/af_can.c can_send).
  CanRxEvent ev;
  EXPECT_EQ(t.read(ev), CanIoStatus::kDown);
  EXPECT_EQ(t.write(frame(0x10040A14, 3)), CanIoStatus::kDown);
  EXPECT_EQ(t.write(frame(0x10040A14, 3)), CanIoStatus::kDown);
  ASSERT_EQ(std::system("ip link set vcan0 up"), 0);
  EXPECT_TRUE(t.link_up());
  ASSERT_EQ(t.open(), CanIoStatus::kOk);
  EXPECT_EQ(t.write(frame(0x10040A14, 4)), CanIoStatus::kOk);
  ASSERT_TRUE(read_one(t, ev));
  EXPECT_EQ(ev.kind, CanRxEvent::Kind::kTxConfirm);
}

TEST(SocketCan, MissingInterfaceIsDown) {
  REQUIRE_VCAN();
  SocketCanTransport t("vcan-none", {}, true);
  EXPECT_EQ(t.open(), CanIoStatus::kDown);
  EXPECT_FALSE(t.link_up());
}

}  // namespace
}  // namespace irbl::hal
