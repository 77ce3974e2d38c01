#include "odometry_forwarder.hpp"

#include <arpa/inet.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <span>

#include "irbl/hal/odometry_udp/odometry_message.hpp"
#ifdef IRBL_HAVE_ODOMETRY_AUTH
#include "irbl/hal/linux/key_file.hpp"
#include "irbl/hal/odometry_udp/odometry_auth.hpp"
#endif

namespace irbl::rosapp {
namespace odo = hal::odometry_udp;

bool parse_transform(const std::string& text, RigidTransform* out) {
  double v[6] = {};
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf%c", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &tail) != 6) {
    return false;
  }
  for (double x : v) {
    if (!std::isfinite(x)) return false;
  }
  constexpr double kDeg = std::numbers::pi / 180.0;
  out->t = Vec3(v[0], v[1], v[2]);
  out->q = Eigen::AngleAxisd(v[5] * kDeg, Vec3::UnitZ()) * Eigen::AngleAxisd(v[4] * kDeg, Vec3::UnitY()) *
           Eigen::AngleAxisd(v[3] * kDeg, Vec3::UnitX());
  return true;
}

BodyOdometry body_odometry(const SensorOdometry& s, const RigidTransform& body_from_sensor,
                           const RigidTransform& mission_from_odom) {
  // In the odometry's world W: R_wb = R_ws R_bs^-1, p_ws = p_wb + R_wb t_bs; the body's origin
  // moves with the sensor's plus the lever arm's rotation, v_b = v_s + w_W x (p_b - p_s).
  const Eigen::Quaterniond q_wb = (s.attitude * body_from_sensor.q.conjugate()).normalized();
  const Vec3 p_wb = s.position - q_wb * body_from_sensor.t;
  const Vec3 w_world = s.attitude * s.angular_rate;
  const Vec3 v_wb = s.velocity + w_world.cross(p_wb - s.position);
  BodyOdometry b;
  b.position = mission_from_odom.q * p_wb + mission_from_odom.t;
  b.attitude = (mission_from_odom.q * q_wb).normalized();
  b.velocity = mission_from_odom.q * v_wb;
  b.angular_rate = body_from_sensor.q * s.angular_rate;
  return b;
}

OdometryForwarder::~OdometryForwarder() {
  if (fd_ >= 0) ::close(fd_);
  volatile std::uint8_t* k = key_.data();
  for (std::size_t i = 0; i < key_.size(); ++i) k[i] = 0;
}

namespace {

bool parse_address(const std::string& text, bool port_required, sockaddr_in* out) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos && port_required) return false;
  const std::string ip = colon == std::string::npos ? text : text.substr(0, colon);
  *out = sockaddr_in{};
  out->sin_family = AF_INET;
  if (inet_pton(AF_INET, ip.c_str(), &out->sin_addr) != 1) return false;
  if (colon != std::string::npos) {
    const std::string port = text.substr(colon + 1);
    if (port.empty() || port.size() > 5 ||
        !std::all_of(port.begin(), port.end(), [](char c) { return c >= '0' && c <= '9'; })) {
      return false;
    }
    const int p = std::stoi(port);
    if (p < (port_required ? 1 : 0) || p > 65535) return false;
    out->sin_port = htons(static_cast<std::uint16_t>(p));
  }
  return true;
}

}  // namespace

std::string OdometryForwarder::open(const std::string& to, const std::string& from, const std::string& key_file) {
  if (!parse_address(to, true, &dst_)) return "--to must be IP:PORT (got '" + to + "')";
  sockaddr_in src{};
  if (!from.empty() && !parse_address(from, false, &src)) return "--from must be IP[:PORT] (got '" + from + "')";
  if (!key_file.empty()) {
#ifdef IRBL_HAVE_ODOMETRY_AUTH
    std::string detail;
    const auto e = hal::linux_backend::read_key_file(key_file, key_, &detail);
    if (e != hal::linux_backend::KeyFileError::kOk) {
      return "key file " + key_file + ": " + hal::linux_backend::to_string(e) + " (" + detail + ")";
    }
    if (!odo::auth_init()) return "libsodium failed to initialise";
    sign_ = true;
#else
    return "this build has no message authentication (libsodium): cannot sign with " + key_file;
#endif
  }
  fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd_ < 0) return "socket failed";
  if (!from.empty() && ::bind(fd_, reinterpret_cast<const sockaddr*>(&src), sizeof src) != 0) {
    return "cannot bind the sender to " + from;
  }
  return "";
}

bool OdometryForwarder::send(const BodyOdometry& b, std::int64_t stamp_mono_ns) {
  odo::OdometryMessage m;
  m.sequence = sequence_++;
  m.stamp_ns = stamp_mono_ns;
  m.position = {b.position.x(), b.position.y(), b.position.z()};
  m.velocity = {static_cast<float>(b.velocity.x()), static_cast<float>(b.velocity.y()),
                static_cast<float>(b.velocity.z())};
  m.attitude = {static_cast<float>(b.attitude.w()), static_cast<float>(b.attitude.x()),
                static_cast<float>(b.attitude.y()), static_cast<float>(b.attitude.z())};
  m.angular_rate = {static_cast<float>(b.angular_rate.x()), static_cast<float>(b.angular_rate.y()),
                    static_cast<float>(b.angular_rate.z())};
  std::array<std::uint8_t, odo::kSignedMessageSize> buf{};
  std::size_t len = odo::kMessageSize;
  if (sign_) {
#ifdef IRBL_HAVE_ODOMETRY_AUTH
    // The counter is wall-clock ns, so it keeps rising when the forwarder restarts.
    const auto wall =
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
            .count();
    counter_ = std::max(counter_ + 1, static_cast<std::uint64_t>(wall));
    odo::OdometryKey key;
    key.bytes = key_;
    odo::encode_signed(m, counter_, key, buf);
    len = odo::kSignedMessageSize;
#endif
  } else {
    odo::encode(m, std::span<std::uint8_t, odo::kMessageSize>(buf.data(), odo::kMessageSize));
  }
  if (::sendto(fd_, buf.data(), len, 0, reinterpret_cast<const sockaddr*>(&dst_), sizeof dst_) < 0) {
    ++send_errors_;
    return false;
  }
  ++sent_;
  return true;
}

}  // namespace irbl::rosapp
