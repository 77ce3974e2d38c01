// The authentication verdicts' names, apart from the MAC so that builds without libsodium (the
// cross builds) still report the counters of a receiver that refuses keys.
#include "irbl/hal/odometry_udp/odometry_auth.hpp"

namespace irbl::hal::odometry_udp {

const char* to_string(AuthVerdict v) {
  switch (v) {
    case AuthVerdict::kOk: return "ok";
    case AuthVerdict::kUnsigned: return "unsigned";
    case AuthVerdict::kTruncated: return "truncated";
    case AuthVerdict::kMalformed: return "malformed";
    case AuthVerdict::kBadMac: return "bad_mac";
    case AuthVerdict::kReplay: return "replay";
    case AuthVerdict::kCount: break;
  }
  return "unknown";
}

}  // namespace irbl::hal::odometry_udp
