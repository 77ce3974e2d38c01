// Preflight checks against fake sysfs trees (Environment::sys_root) and the Livox discovery
// frames against the CRC check values of shared/specs/lidar-and-can-protocols.md A2b.
#include "preflight/preflight.hpp"

#include <gtest/gtest.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "flight_config.hpp"
#include "preflight/livox_discovery.hpp"

namespace fs = std::filesystem;
using namespace irbl::app;
using namespace irbl::app::preflight;

namespace {

const std::uint8_t kCheck[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};

TEST(LivoxDiscovery, CrcCheckValuesFromSpec) {
  EXPECT_EQ(livox::crc16_ccitt_false(kCheck), 0x29B1);  // A2b CRC-16/CCITT-FALSE check
  EXPECT_EQ(livox::crc32_ieee(kCheck), 0xCBF43926u);    // A2b CRC-32 check
}

TEST(LivoxDiscovery, RequestLayout) {
  std::array<std::uint8_t, livox::kHeaderSize> f{};
  livox::build_discovery_request(0x01020304u, f);
  EXPECT_EQ(f[0], 0xAA);
  EXPECT_EQ(f[2] | (f[3] << 8), 24);
  EXPECT_EQ(f[4], 0x04);
  EXPECT_EQ(f[7], 0x01);
  EXPECT_EQ(f[8] | (f[9] << 8), 0x0000);
  EXPECT_EQ(f[10], 0);  // REQ
  EXPECT_EQ(f[18] | (f[19] << 8), livox::crc16_ccitt_false(std::span<const std::uint8_t>(f.data(), 18)));
  livox::DiscoveryAck ack;
  EXPECT_EQ(livox::parse_discovery_ack(f, ack), livox::AckError::kNotAck);  // our own request echoed back
}

std::vector<std::uint8_t> make_ack(std::size_t data_len) {
  std::vector<std::uint8_t> f(livox::kHeaderSize + data_len, 0);
  f[0] = 0xAA;
  f[2] = static_cast<std::uint8_t>(f.size());
  f[3] = static_cast<std::uint8_t>(f.size() >> 8);
  f[4] = 7;
  f[10] = 1;  // ACK
  f[11] = 1;  // lidar
  for (std::size_t i = 0; i < data_len; ++i) f[24 + i] = static_cast<std::uint8_t>(i * 37 + 1);
  const std::uint16_t c16 = livox::crc16_ccitt_false(std::span<const std::uint8_t>(f.data(), 18));
  f[18] = static_cast<std::uint8_t>(c16);
  f[19] = static_cast<std::uint8_t>(c16 >> 8);
  const std::uint32_t c32 = data_len ? livox::crc32_ieee(std::span<const std::uint8_t>(f.data() + 24, data_len)) : 0;
  for (int i = 0; i < 4; ++i) f[20 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(c32 >> (8 * i));
  return f;
}

TEST(LivoxDiscovery, AckAcceptedAndEveryCorruptionRejected) {
  std::vector<std::uint8_t> f = make_ack(24);
  livox::DiscoveryAck ack;
  ASSERT_EQ(livox::parse_discovery_ack(f, ack), livox::AckError::kOk);
  EXPECT_EQ(ack.seq, 7u);
  EXPECT_EQ(ack.data_len, 24u);
  // Any single flipped bit anywhere is caught (a CRC field, a checked field or the length; the
  // reserved bytes 12..17 are covered by the header CRC).
  for (std::size_t byte = 0; byte < f.size(); ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      std::vector<std::uint8_t> g = f;
      g[byte] = static_cast<std::uint8_t>(g[byte] ^ (1u << bit));
      EXPECT_NE(livox::parse_discovery_ack(g, ack), livox::AckError::kOk) << "byte " << byte << " bit " << bit;
    }
  }
  for (std::size_t n = 0; n < f.size(); ++n) {
    EXPECT_NE(livox::parse_discovery_ack(std::span<const std::uint8_t>(f.data(), n), ack), livox::AckError::kOk);
  }
}

// ---- fake sysfs trees ------------------------------------------------------------------------
struct FakeRoot {
  fs::path root;
  FakeRoot() {
    root = fs::temp_directory_path() / ("irbl-preflight-" + std::to_string(getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root);
  }
  ~FakeRoot() { fs::remove_all(root); }
  void put(const std::string& rel, const std::string& text) const {
    const fs::path p = root / rel;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text << "\n";
  }
  void cpus(const std::string& online, const std::string& isolated, const std::string& governor) const {
    put("sys/devices/system/cpu/online", online);
    put("sys/devices/system/cpu/isolated", isolated);
    for (int c = 0; c < 4; ++c) {
      if (!governor.empty())
        put("sys/devices/system/cpu/cpu" + std::to_string(c) + "/cpufreq/scaling_governor", governor);
    }
  }
  void link(const std::string& name, int type, const std::string& flags, const std::string& oper) const {
    put("sys/class/net/" + name + "/type", std::to_string(type));
    put("sys/class/net/" + name + "/ifindex", "7");
    put("sys/class/net/" + name + "/flags", flags);
    put("sys/class/net/" + name + "/operstate", oper);
  }
  [[nodiscard]] Environment env() const { return Environment{root.string(), ""}; }
};

const CheckResult& row(const std::vector<CheckResult>& rows, const std::string& name) {
  auto it = std::find_if(rows.begin(), rows.end(), [&](const CheckResult& r) { return r.name == name; });
  if (it == rows.end()) throw std::runtime_error("no row " + name);
  return *it;
}

FlightConfig pinned_config() {
  FlightConfig c;
  c.attitude.cpu = 0;  // CPU 0 is in every test process's affinity
  c.position.cpu = 0;
  return c;
}

TEST(Preflight, GovernorAndIsolatedPassOnPerformanceIsolatedCpus) {
  FakeRoot r;
  r.cpus("0-3", "0-1", "performance");
  const auto rows = check_rt(pinned_config(), r.env());
  EXPECT_EQ(row(rows, "cpu_governor").status, Status::kPass) << row(rows, "cpu_governor").detail;
  EXPECT_EQ(row(rows, "isolated_cpus").status, Status::kPass) << row(rows, "isolated_cpus").detail;
  EXPECT_EQ(row(rows, "cpu_affinity").status, Status::kPass) << row(rows, "cpu_affinity").detail;
}

TEST(Preflight, PowersaveGovernorAndNoIsolationWarn) {
  FakeRoot r;
  r.cpus("0-3", "", "powersave");
  const auto rows = check_rt(pinned_config(), r.env());
  EXPECT_EQ(row(rows, "cpu_governor").status, Status::kWarn);
  EXPECT_NE(row(rows, "cpu_governor").detail.find("powersave"), std::string::npos);
  EXPECT_EQ(row(rows, "isolated_cpus").status, Status::kWarn);
  EXPECT_NE(row(rows, "isolated_cpus").detail.find("isolcpus=0"), std::string::npos);
}

TEST(Preflight, MissingCpufreqWarns) {
  FakeRoot r;
  r.cpus("0-3", "0", "");
  EXPECT_EQ(row(check_rt(pinned_config(), r.env()), "cpu_governor").status, Status::kWarn);
}

TEST(Preflight, PinnedCpuOfflineFails) {
  FakeRoot r;
  r.cpus("0-1", "", "performance");
  FlightConfig c = pinned_config();
  c.map.cpu = 3;
  const auto rows = check_rt(c, r.env());
  const CheckResult& a = row(rows, "cpu_affinity");
  EXPECT_EQ(a.status, Status::kFail);
  EXPECT_NE(a.detail.find("CPU 3"), std::string::npos);
}

TEST(Preflight, ClocksourceRows) {
  FakeRoot r;
  const char* cs = "sys/devices/system/clocksource/clocksource0/current_clocksource";
  FlightConfig c;
  r.put(cs, "tsc");
  EXPECT_EQ(row(check_system(c, r.env()), "clocksource").status, Status::kPass);
  r.put(cs, "arch_sys_counter");
  EXPECT_EQ(row(check_system(c, r.env()), "clocksource").status, Status::kPass);
  r.put(cs, "hpet");
  EXPECT_EQ(row(check_system(c, r.env()), "clocksource").status, Status::kWarn);
  r.put(cs, "jiffies");
  EXPECT_EQ(row(check_system(c, r.env()), "clocksource").status, Status::kFail);
}

TEST(Preflight, LogDiskAgainstStatvfs) {
  FakeRoot r;
  r.put("log/.keep", "");
  struct statvfs st {};
  ASSERT_EQ(statvfs(r.root.c_str(), &st), 0);
  const auto free_mb = static_cast<long long>(st.f_bavail) * static_cast<long long>(st.f_frsize) / (1024 * 1024);
  ASSERT_GT(free_mb, 8);
  FlightConfig c;
  c.deploy.log_dir = (r.root / "log").string();
  c.deploy.min_free_disk_mb = static_cast<int>(free_mb / 8);
  EXPECT_EQ(row(check_system(c, r.env()), "log_disk").status, Status::kPass)
      << row(check_system(c, r.env()), "log_disk").detail;
  c.deploy.min_free_disk_mb = static_cast<int>(free_mb / 2);
  EXPECT_EQ(row(check_system(c, r.env()), "log_disk").status, Status::kWarn);
  c.deploy.min_free_disk_mb = static_cast<int>(free_mb + 1024);
  const auto rows = check_system(c, r.env());
  const CheckResult& f = row(rows, "log_disk");
  EXPECT_EQ(f.status, Status::kFail);
  // The detail reports statvfs's figure (within what other writers change meanwhile).
  const long long reported = std::atoll(f.detail.c_str());
  EXPECT_NEAR(static_cast<double>(reported), static_cast<double>(free_mb), 64.0) << f.detail;
  // A log folder the unit will create is judged on its parent.
  c.deploy.log_dir = (r.root / "log" / "not-yet").string();
  c.deploy.min_free_disk_mb = 1;
  EXPECT_EQ(row(check_system(c, r.env()), "log_disk").status, Status::kPass);
}

TEST(Preflight, CanLinkFromSysfs) {
  FakeRoot r;
  FlightConfig c;
  c.esc.interface = "can0";
  auto rows = check_can(c, r.env());
  EXPECT_EQ(row(rows, "can_link").status, Status::kFail);
  EXPECT_NE(row(rows, "can_link").detail.find("no such interface"), std::string::npos);
  EXPECT_EQ(row(rows, "esc_nodestatus").status, Status::kFail);
  r.link("can0", 1, "0x1003", "up");  // an Ethernet port named can0
  EXPECT_NE(row(check_can(c, r.env()), "can_link").detail.find("not a CAN interface"), std::string::npos);
  r.link("can0", 280, "0x80", "down");
  rows = check_can(c, r.env());
  EXPECT_EQ(row(rows, "can_link").status, Status::kFail);
  EXPECT_NE(row(rows, "can_link").detail.find("down"), std::string::npos);
  r.link("can0", 280, "0xc1", "up");  // IFF_UP | IFF_NOARP | IFF_RUNNING, as ip link shows CAN
  rows = check_can(c, r.env());
  EXPECT_EQ(row(rows, "can_link").status, Status::kPass) << row(rows, "can_link").detail;
  EXPECT_EQ(row(rows, "can_bitrate").status, Status::kWarn);  // fake root: no rtnetlink
}

TEST(Preflight, LidarLinkFromSysfs) {
  FakeRoot r;
  FlightConfig c;
  c.deploy.lidar_interface = "eth9";
  auto rows = check_lidar(c, r.env());
  EXPECT_EQ(row(rows, "lidar_link").status, Status::kFail);
  EXPECT_EQ(row(rows, "lidar_discovery").status, Status::kFail);
  r.link("eth9", 1, "0x1002", "down");
  EXPECT_NE(row(check_lidar(c, r.env()), "lidar_link").detail.find("down"), std::string::npos);
  r.link("eth9", 1, "0x1003", "up");
  c.lidar.host_ip = "203.0.113.77";  // TEST-NET-3: on no interface of this machine
  EXPECT_NE(row(check_lidar(c, r.env()), "lidar_link").detail.find("nothing holds"), std::string::npos);
}

TEST(Preflight, ConfigRowAndTable) {
  const fs::path bad = fs::temp_directory_path() / ("irbl-bad-" + std::to_string(getpid()) + ".toml");
  std::ofstream(bad) << "[cell]\nd_u = -1\n";
  Request req;
  req.config_path = bad.string();
  req.only = {"config", "clocksource"};
  const auto rows = run(req);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].status, Status::kFail);
  EXPECT_NE(rows[0].detail.find("cell.d_u"), std::string::npos);
  EXPECT_EQ(exit_code(rows), 1);
  const std::string t = format_table(rows);
  EXPECT_NE(t.find("config           FAIL"), std::string::npos) << t;
  EXPECT_NE(t.find("NOT READY"), std::string::npos);
  fs::remove(bad);
}

TEST(Preflight, CpuListParser) {
  std::vector<int> v;
  ASSERT_TRUE(parse_cpu_list("0-2,5,7-8", v));
  EXPECT_EQ(v, (std::vector<int>{0, 1, 2, 5, 7, 8}));
  ASSERT_TRUE(parse_cpu_list("", v));
  EXPECT_TRUE(v.empty());
  EXPECT_FALSE(parse_cpu_list("3-1", v));
  EXPECT_FALSE(parse_cpu_list("a", v));
}

TEST(DeployConfig, PackagedDefaultConfigLoads) {
  FlightConfig c;
  const std::string err = load_flight_config(IRBL_DEPLOY_DIR "/flight.toml", c);
  EXPECT_EQ(err, "");
  EXPECT_EQ(c.attitude.cpu, 1);
  EXPECT_EQ(c.deploy.lidar_interface, "eth0");
  EXPECT_EQ(c.esc.interface, "can0");
}

TEST(DeployConfig, BadDeployValuesNamed) {
  FlightConfig c;
  EXPECT_EQ(parse_flight_config("[deploy]\ncan_bitrate = 5\n", c), "deploy.can_bitrate: must be in [10000, 1000000]");
  c = FlightConfig{};
  EXPECT_EQ(parse_flight_config("[deploy]\nlog_dir = \"rel\"\n", c), "deploy.log_dir: must be an absolute path");
  c = FlightConfig{};
  EXPECT_EQ(parse_flight_config("[deploy]\nbogus = 1\n", c), "deploy.bogus: unknown key");
}

}  // namespace
