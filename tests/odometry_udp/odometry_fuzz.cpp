// libFuzzer entry point for the external odometry message: decode + stream check of arbitrary
// bytes must never crash, hang or accept a message that decode() rejects. Built as a fuzzer with
// clang (-DIRBL_BUILD_FUZZ=ON); in the normal build, odometry_fuzz_replay.cpp runs the seed
// corpus through this same function.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "irbl/hal/odometry_udp/odometry_message.hpp"
#include "irbl/hal/odometry_udp/odometry_stream_check.hpp"

namespace odo = irbl::hal::odometry_udp;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static odo::OdometryStreamCheck check;  // state carries over: streams of fuzzed datagrams
  const std::span<const std::uint8_t> d(data, size);
  odo::OdometryMessage m;
  const odo::DecodeError e = odo::decode(d, m);
  odo::OdometryMessage out;
  const odo::OdometryFault f = check.on_datagram(d, m.stamp_ns, out);
  if (f == odo::OdometryFault::kNone && e != odo::DecodeError::kOk) std::abort();  // accepted a bad datagram
  if (e == odo::DecodeError::kOk) {
    // Round trip: re-encoding the decoded message gives the same bytes.
    std::uint8_t again[odo::kMessageSize];
    odo::encode(m, std::span<std::uint8_t, odo::kMessageSize>(again, odo::kMessageSize));
    for (std::size_t i = 0; i < odo::kMessageSize; ++i) {
      if (again[i] != data[i]) std::abort();
    }
  }
  (void)check.check_timeout(static_cast<std::int64_t>(size) * 1000);
  return 0;
}
