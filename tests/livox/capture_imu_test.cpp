// The committed capture's IMU (hil/captures/forest_flight.pcap, made by irbl-lidar-synth from the
// smooth trajectory's analytic derivatives) against its ground truth: integrated from the first
// row's pose, it reproduces every row of the trajectory; every record is the steady turn the
// trajectory flies (gen_trajectory.py: 1 m/s forward, 0.5 rad/s yaw, level), the first and last
// included. And the point stream's udp_cnt starts again at every 100 ms frame.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "irbl/hal/livox/packet_parser.hpp"
#include "irbl/hal/replay/pcap_file.hpp"
#include "irbl/hal/replay/udp_frame.hpp"

using namespace irbl::hal;

namespace {

constexpr double kG = livox::kStandardGravity;

struct CaptureStreams {
  std::vector<livox::ImuRecord> imu;  // SI units, sensor time
  std::vector<std::uint16_t> point_udp_cnt;
};

CaptureStreams read_capture() {
  CaptureStreams c;
  replay::PcapReader reader;
  EXPECT_TRUE(reader.open(std::string(IRBL_HIL_CAPTURES) + "/forest_flight.pcap"));
  std::int64_t stamp = 0;
  std::span<const std::uint8_t> frame;
  livox::ParsedPacket pkt;
  while (reader.next(stamp, frame)) {
    replay::UdpEndpoints ep;
    std::span<const std::uint8_t> payload;
    if (replay::parse_udp_frame(frame, ep, payload) != replay::FrameStatus::kOk) continue;
    EXPECT_EQ(livox::parse_packet(payload, livox::CrcMode::kRequire, pkt), livox::ParseStatus::kOk);
    if (pkt.is_imu()) {
      c.imu.push_back(pkt.imu);
    } else {
      c.point_udp_cnt.push_back(pkt.header.udp_cnt);
    }
  }
  return c;
}

nlohmann::json truth() {
  std::ifstream in(std::string(IRBL_HIL_CAPTURES) + "/forest_flight.truth.json");
  return nlohmann::json::parse(in);
}

struct Row {
  double t;
  Eigen::Vector3d p;
  Eigen::Quaterniond q;
};

std::vector<Row> rows(const nlohmann::json& t) {
  std::vector<Row> r;
  for (const auto& x : t["trajectory"])
    r.push_back({x[0].get<double>(),
                 {x[1].get<double>(), x[2].get<double>(), x[3].get<double>()},
                 Eigen::Quaterniond(x[4].get<double>(), x[5].get<double>(), x[6].get<double>(), x[7].get<double>())
                     .normalized()});
  return r;
}

Eigen::Vector3d gyro(const livox::ImuRecord& r) { return {r.gyro[0], r.gyro[1], r.gyro[2]}; }
Eigen::Vector3d accel(const livox::ImuRecord& r) { return {r.accel[0], r.accel[1], r.accel[2]}; }

}  // namespace

// Strapdown integration at the IMU's 200 Hz (attitude with the mean rate of each step; velocity
// and position with the acceleration linear over the step), from the first row's position and
// attitude and the velocity of the first three rows (a second-order difference, about 1e-5 m/s
// off). Bounds: 1 mm in position and 0.1 mrad in attitude at every row over the 1.2 s; the
// differences the generator used before gave +-20 g at the ends, metres off.
TEST(CaptureImu, IntegratesToTheGroundTruthTrajectory) {
  const nlohmann::json t = truth();
  const std::vector<Row> traj = rows(t);
  const CaptureStreams c = read_capture();
  ASSERT_EQ(c.imu.size(), t["imu_packets"].get<std::size_t>());
  ASSERT_GE(traj.size(), 3u);
  const auto boot = t["sensor_boot_ns"].get<std::int64_t>();
  const double h = traj[1].t - traj[0].t;
  Eigen::Vector3d p = traj[0].p;
  Eigen::Vector3d v = (-3.0 * traj[0].p + 4.0 * traj[1].p - traj[2].p) / (2.0 * h);
  Eigen::Quaterniond q = traj[0].q;
  ASSERT_EQ(c.imu.front().t_ns - boot, static_cast<std::int64_t>(std::llround(traj[0].t * 1e9)));
  const Eigen::Vector3d g(0, 0, kG);
  double worst_p = 0, worst_q = 0;
  std::size_t row = 1, compared = 0;
  for (std::size_t k = 0; k + 1 < c.imu.size(); ++k) {
    const double dt = static_cast<double>(c.imu[k + 1].t_ns - c.imu[k].t_ns) * 1e-9;
    const Eigen::Vector3d a0 = q * accel(c.imu[k]) - g;
    const Eigen::Vector3d w = 0.5 * (gyro(c.imu[k]) + gyro(c.imu[k + 1]));
    const Eigen::Quaterniond q1 =
        (q * Eigen::Quaterniond(Eigen::AngleAxisd(w.norm() * dt, w.normalized()))).normalized();
    const Eigen::Vector3d a1 = q1 * accel(c.imu[k + 1]) - g;
    p += v * dt + (a0 / 3.0 + a1 / 6.0) * dt * dt;
    v += 0.5 * (a0 + a1) * dt;
    q = q1;
    const double tk = static_cast<double>(c.imu[k + 1].t_ns - boot) * 1e-9;
    while (row < traj.size() && traj[row].t < tk - 1e-9) ++row;
    if (row < traj.size() && std::abs(traj[row].t - tk) < 1e-9) {
      worst_p = std::max(worst_p, (p - traj[row].p).norm());
      worst_q = std::max(worst_q, q.angularDistance(traj[row].q));
      ++compared;
    }
  }
  EXPECT_EQ(compared, traj.size() - 1) << "every row after the first met an IMU record";
  std::printf("IMU integrated over %zu rows: worst position error %.3g m, attitude %.3g rad\n", compared, worst_p,
              worst_q);
  EXPECT_LT(worst_p, 1e-3);
  EXPECT_LT(worst_q, 1e-4);
}

// Every record, the first and the last too: yaw rate 0.5 rad/s, specific force (0, v w, g) in the
// body frame (the centripetal 0.5 m/s^2 of 1 m/s at 0.5 rad/s, and gravity), within 1e-4.
TEST(CaptureImu, EveryRecordIsTheSteadyTurn) {
  const CaptureStreams c = read_capture();
  ASSERT_FALSE(c.imu.empty());
  for (std::size_t k = 0; k < c.imu.size(); ++k) {
    EXPECT_NEAR((gyro(c.imu[k]) - Eigen::Vector3d(0, 0, 0.5)).norm(), 0.0, 1e-4) << "record " << k;
    EXPECT_NEAR((accel(c.imu[k]) - Eigen::Vector3d(0, 0.5, kG)).norm(), 0.0, 1e-4 * kG) << "record " << k;
  }
}

// udp_cnt: +1 per packet, 0 in the packet that holds a 100 ms frame's first point (fact sheet
// A2), so the decoder sees one restart per frame after the first and never a gap.
TEST(CapturePoints, UdpCntStartsAgainAtEveryFrame) {
  const nlohmann::json t = truth();
  const CaptureStreams c = read_capture();
  ASSERT_EQ(c.point_udp_cnt.size(), t["point_packets"].get<std::size_t>());
  std::size_t zeros = 0;
  for (std::size_t k = 0; k < c.point_udp_cnt.size(); ++k) {
    if (c.point_udp_cnt[k] == 0) {
      ++zeros;
    } else {
      ASSERT_GT(k, 0u);
      EXPECT_EQ(c.point_udp_cnt[k], c.point_udp_cnt[k - 1] + 1) << "packet " << k;
    }
  }
  EXPECT_EQ(zeros, t["windows"].size());
  livox::PacketDecoder dec(livox::CrcMode::kRequire);
  replay::PcapReader reader;
  ASSERT_TRUE(reader.open(std::string(IRBL_HIL_CAPTURES) + "/forest_flight.pcap"));
  std::int64_t stamp = 0;
  std::span<const std::uint8_t> frame;
  livox::ParsedPacket pkt;
  while (reader.next(stamp, frame)) {
    replay::UdpEndpoints ep;
    std::span<const std::uint8_t> payload;
    if (replay::parse_udp_frame(frame, ep, payload) == replay::FrameStatus::kOk) (void)dec.decode(payload, pkt);
  }
  EXPECT_EQ(dec.counters().restarts, t["windows"].size() - 1);
  EXPECT_EQ(dec.counters().gaps + dec.counters().out_of_order + dec.counters().rejected(), 0u);
}
