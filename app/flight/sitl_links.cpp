#include "sitl_links.hpp"

#include <algorithm>
#include <cmath>
#include <span>

#include "irbl/hal/livox/packet_encoder.hpp"
#include "irbl/hal/odometry_udp/odometry_message.hpp"

namespace irbl::app {
namespace {
constexpr std::size_t kDatagramBytes = 1500;
}  // namespace

void SitlLidarLink::deliver(const std::uint8_t* data, std::size_t size, std::int64_t arrival_ns) {
  if (decoder_.decode(std::span<const std::uint8_t>(data, size), parsed_) != hal::livox::ParseStatus::kOk) return;
  // As the live receiver: the stamp against the arrival, then the frame.
  if (!assembler_.check_time(static_cast<std::int64_t>(parsed_.header.timestamp_ns), arrival_ns)) return;
  assembler_.add_packet(parsed_);
}

void SitlLidarLink::send(const models::LidarScan& scan) {
  namespace lx = hal::livox;
  std::array<lx::CartesianHighRaw, lx::kPointsPerPacket> raw{};
  std::array<std::uint8_t, kDatagramBytes> pkt{}, held{};
  std::size_t held_size = 0;
  std::int64_t arrival = 0;  // on the SITL's clock: when the packet's last point was measured
  const double loss = loss_.load(), burst = burst_.load(), reorder = reorder_.load(), duplicate = duplicate_.load(),
               corrupt = corrupt_.load();
  std::uint16_t udp_cnt = 0;
  const std::int64_t clock_step = clock_step_ns_.load();
  for (std::size_t first = 0; first < scan.size; first += lx::kPointsPerPacket) {
    const std::size_t n = std::min<std::size_t>(lx::kPointsPerPacket, scan.size - first);
    for (std::size_t i = 0; i < n; ++i) {
      const estimation::ScanPoint& s = scan.sensor[first + i];
      raw[i] = lx::to_cartesian_high(s.p.x(), s.p.y(), s.p.z(),
                                     static_cast<std::uint8_t>(std::clamp(std::lround(s.reflectivity), 0L, 255L)), 0);
    }
    lx::EncodeHeader h;
    h.udp_cnt = udp_cnt++;
    h.frame_cnt = frame_cnt_;
    h.timestamp_ns = static_cast<std::uint64_t>(scan.sensor[first].t_ns + clock_step);
    // Points are evenly spaced in time within a packet (A2: time_interval, 0.1 us units).
    const std::int64_t span_ns = n > 1 ? scan.sensor[first + n - 1].t_ns - scan.sensor[first].t_ns : 0;
    h.time_interval = static_cast<std::uint16_t>(
        std::clamp<std::int64_t>(n > 1 ? span_ns / static_cast<std::int64_t>(n - 1) / 100 : 0, 0, 65535));
    const std::size_t size = lx::encode_cartesian_high(h, std::span<const lx::CartesianHighRaw>(raw.data(), n), pkt);
    if (size == 0) continue;
    arrival = scan.sensor[first + n - 1].t_ns;
    ++counters_.sent;
    // Loss: independent, or in bursts of kBurstLength (a burst starts at rate/length per datagram).
    if (burst_left_ > 0 || (burst > 0.0 && rng_.uniform() < burst / kBurstLength)) {
      burst_left_ = burst_left_ > 0 ? burst_left_ - 1 : kBurstLength - 1;
      ++counters_.lost;
      continue;
    }
    if (loss > 0.0 && rng_.uniform() < loss) {
      ++counters_.lost;
      continue;
    }
    if (corrupt > 0.0 && rng_.uniform() < corrupt) {
      pkt[36 + static_cast<std::size_t>(rng_.uniform() * static_cast<double>(size - 36)) % (size - 36)] ^= 0x5a;
      ++counters_.corrupted;
    }
    const int copies = duplicate > 0.0 && rng_.uniform() < duplicate ? 2 : 1;
    counters_.duplicated += static_cast<std::uint64_t>(copies - 1);
    if (held_size == 0 && reorder > 0.0 && rng_.uniform() < reorder) {  // held back behind the next one
      std::copy_n(pkt.begin(), size, held.begin());
      held_size = size;
      ++counters_.reordered;
      continue;
    }
    for (int c = 0; c < copies; ++c) deliver(pkt.data(), size, arrival);
    if (held_size > 0) {
      deliver(held.data(), held_size, arrival);
      held_size = 0;
    }
  }
  if (held_size > 0) deliver(held.data(), held_size, arrival);
  ++frame_cnt_;
  assembler_.flush();
}

bool SitlOdometryLink::deliver(const std::uint8_t* data, std::size_t size, std::int64_t now,
                               hal::OdometrySample& out) {
  namespace ou = hal::odometry_udp;
  ou::OdometryMessage m;
  const ou::OdometryFault f = check_.on_datagram(std::span<const std::uint8_t>(data, size), now, m);
  if (ou::OdometryStreamCheck::is_integrity_fault(f)) integrity_.fetch_add(1);
  if (f != ou::OdometryFault::kNone) return false;
  out.stamp_ns = m.stamp_ns;
  out.position = Vec3(m.position[0], m.position[1], m.position[2]);
  out.velocity = Vec3(m.velocity[0], m.velocity[1], m.velocity[2]);
  out.attitude = Eigen::Quaterniond(m.attitude[0], m.attitude[1], m.attitude[2], m.attitude[3]).normalized();
  return true;
}

bool SitlOdometryLink::send(const hal::OdometrySample& s, std::int64_t now, hal::OdometrySample& out) {
  namespace ou = hal::odometry_udp;
  const double rate = rate_hz_.load();
  if (rate > 0.0 && last_sent_ns_ > 0 && static_cast<double>(now - last_sent_ns_) < 1e9 / rate - 1.0) return false;
  last_sent_ns_ = now;
  ou::OdometryMessage m;
  m.sequence = ++sequence_;
  m.stamp_ns = now - static_cast<std::int64_t>(stale_s_.load() * 1e9) + clock_step_ns_.load();
  const double jump = jump_.load();
  for (std::size_t i = 0; i < 3; ++i) m.position[i] = s.position[static_cast<Eigen::Index>(i)] + (i == 0 ? jump : 0.0);
  if (nan_.load()) m.position[0] = std::nan("");
  for (std::size_t i = 0; i < 3; ++i) m.velocity[i] = static_cast<float>(s.velocity[static_cast<Eigen::Index>(i)]);
  m.attitude = {static_cast<float>(s.attitude.w()), static_cast<float>(s.attitude.x()),
                static_cast<float>(s.attitude.y()), static_cast<float>(s.attitude.z())};
  std::array<std::uint8_t, ou::kMessageSize> dgram{};
  ou::encode(m, dgram);
  ++counters_.sent;
  const double corrupt = corrupt_.load();
  if (corrupt > 0.0 && rng_.uniform() < corrupt) {
    dgram[static_cast<std::size_t>(rng_.uniform() * 160.0) % 160 + 4] ^= 0x5a;
    ++counters_.corrupted;
  }
  const bool ok = deliver(dgram.data(), dgram.size(), now, out);
  const double duplicate = duplicate_.load();
  if (duplicate > 0.0 && rng_.uniform() < duplicate) {
    ++counters_.duplicated;
    hal::OdometrySample again;
    (void)deliver(dgram.data(), dgram.size(), now, again);  // the stream check refuses the repeat
  }
  return ok;
}

}  // namespace irbl::app
