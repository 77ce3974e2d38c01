// Preflight checks against fake sysfs trees (Environment::sys_root), and the LiDAR discovery row
// against the fake MID-360 on loopback (ports moved off the real ones).
#include "preflight/preflight.hpp"

#include <gtest/gtest.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "flight_config.hpp"
#ifdef IRBL_HAVE_FAKE_SENSOR
#include "fake_sensor.hpp"
#endif

namespace fs = std::filesystem;
using namespace irbl::app;
using namespace irbl::app::preflight;

namespace {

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
  [[nodiscard]] Environment env() const {
    Environment e;
    e.sys_root = root.string();
    return e;
  }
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

#ifdef IRBL_HAVE_FAKE_SENSOR
// lidar_discovery is the flight binary's discovery (LivoxControlClient): broadcast from
// lidar.host_ip once a second until lidar.sensor_ip answers from the discovery port. On loopback
// ("lo" in the fake tree, 127.0.0.1 on the real one), against the fake sensor booting late.
struct LoopbackSensor {
  static constexpr std::uint16_t kDisc = 47300, kCmd = 47310;
  FakeRoot root;
  FlightConfig cfg;
  Environment env;
  LoopbackSensor() {
    root.link("lo", 772, "0x9", "unknown");
    cfg.deploy.lidar_interface = "lo";
    cfg.lidar.host_ip = "127.0.0.1";
    cfg.lidar.sensor_ip = "127.0.0.1";
    cfg.lidar.control_port = kCmd;
    env = root.env();
    env.livox_discovery_port = kDisc;
  }
  static irbl::app::FakeSensorConfig sensor(int boot_delay_ms) {
    irbl::app::FakeSensorConfig fc;
    fc.ip = 0x7F000001;
    fc.ports = {kDisc, kDisc, kCmd, kCmd + 1};
    fc.push_period_ms = 0;
    fc.boot_delay_ms = boot_delay_ms;
    fc.sn = "PREFLIGHT0001";
    return fc;
  }
};

TEST(Preflight, LidarDiscoveryFindsALateSensor) {
  LoopbackSensor t;
  t.cfg.deploy.discovery_timeout_s = 5.0;
  irbl::app::FakeSensor fake;
  std::string err;
  ASSERT_TRUE(fake.open(LoopbackSensor::sensor(1500), &err)) << err;
  fake.start();
  const auto rows = check_lidar(t.cfg, t.env);
  fake.stop();
  ASSERT_EQ(row(rows, "lidar_link").status, Status::kPass) << row(rows, "lidar_link").detail;
  const CheckResult& d = row(rows, "lidar_discovery");
  EXPECT_EQ(d.status, Status::kPass) << d.detail;
  // Requests at 0 and 1 s fall in the sensor's boot; the one at 2 s is answered.
  EXPECT_NE(d.detail.find("(3 requests, sn PREFLIGHT0001)"), std::string::npos) << d.detail;
  EXPECT_EQ(d.detail.find("56001"), std::string::npos) << d.detail;
}

TEST(Preflight, LidarDiscoveryNamesSilenceAndOtherSensors) {
  LoopbackSensor t;
  t.cfg.deploy.discovery_timeout_s = 0.3;
  const auto silent = check_lidar(t.cfg, t.env);
  const CheckResult& s = row(silent, "lidar_discovery");
  EXPECT_EQ(s.status, Status::kFail);
  EXPECT_NE(s.detail.find("no discovery answer within 0.3 s (sent from 127.0.0.1:47300 to 255.255.255.255:47300 on lo"),
            std::string::npos)
      << s.detail;

  irbl::app::FakeSensor fake;
  std::string err;
  ASSERT_TRUE(fake.open(LoopbackSensor::sensor(0), &err)) << err;
  fake.start();
  t.cfg.lidar.sensor_ip = "127.0.0.9";  // the sensor answering is 127.0.0.1
  const auto other = check_lidar(t.cfg, t.env);
  fake.stop();
  const CheckResult& o = row(other, "lidar_discovery");
  EXPECT_EQ(o.status, Status::kFail);
  EXPECT_NE(o.detail.find("no answer from lidar.sensor_ip 127.0.0.9; answers came from 127.0.0.1"), std::string::npos)
      << o.detail;
}
#endif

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

// ---- inputs: authentication and reachability, decided on injected interface data --------------
constexpr const char* kProcNetRoute =
    "Iface\tDestination\tGateway \tFlags\tRefCnt\tUse\tMetric\tMask\t\tMTU\tWindow\tIRTT\n"
    "wan0\t00000000\t0101A8C0\t0003\t0\t0\t100\t00000000\t0\t0\t0\n"      // default via 192.168.1.1
    "wan0\t0001A8C0\t00000000\t0001\t0\t0\t100\t00FFFFFF\t0\t0\t0\n"
    "wlan0\t00000A0A\t01020A0A\t0003\t0\t0\t600\t0000FFFF\t0\t0\t0\n"     // 10.10/16 via a gateway
    "lidar0\t0001A8C0\t00000000\t0001\t0\t0\t0\t00FFFFFF\t0\t0\t0\n";   // on-link only

NetView injected_net() {
  NetView n;
  n.addresses = {{"lo", 0x7F000001}, {"wan0", 0xC0A80164}, {"wlan0", 0x0A0A0005}, {"lidar0", 0xC0A80132}};
  n.routed = routed_interfaces(kProcNetRoute);
  return n;
}

TEST(PreflightInputs, RoutedInterfacesFromProcNetRoute) {
  EXPECT_EQ(routed_interfaces(kProcNetRoute), (std::vector<std::string>{"wan0", "wlan0"}));
  EXPECT_TRUE(routed_interfaces("").empty());
  EXPECT_TRUE(routed_interfaces("Iface\tDestination\nbroken line\n").empty());
}

TEST(PreflightInputs, ExposureRows) {
  const NetView n = injected_net();
  struct Case {
    const char* ip;
    Status want;
    const char* says;
  };
  const Case cases[] = {
      {"0.0.0.0", Status::kWarn, "reachable from every interface, routed ones included (wan0,wlan0)"},
      {"127.0.0.1", Status::kPass, "on loopback"},
      {"127.0.0.5", Status::kPass, "on loopback"},
      {"192.168.1.100", Status::kWarn, "on wan0, which has a default or gateway route"},
      {"10.10.0.5", Status::kWarn, "on wlan0"},
      {"192.168.1.50", Status::kPass, "on lidar0 (no default or gateway route)"},
      {"203.0.113.7", Status::kFail, "not an address of this machine"},
      {"eth0", Status::kFail, "not an IPv4 address"},
  };
  for (const Case& c : cases) {
    const CheckResult r = exposure_row("odom_bind", "odometry.bind_ip", c.ip, n);
    EXPECT_EQ(r.name, "odom_bind");
    EXPECT_EQ(r.status, c.want) << c.ip << ": " << r.detail;
    EXPECT_NE(r.detail.find(c.says), std::string::npos) << c.ip << ": " << r.detail;
  }
  NetView unrouted = n;
  unrouted.routed.clear();
  EXPECT_EQ(exposure_row("x", "x", "192.168.1.100", unrouted).status, Status::kPass);
  EXPECT_EQ(exposure_row("x", "x", "0.0.0.0", unrouted).status, Status::kWarn) << "0.0.0.0 warns regardless";
}

TEST(PreflightInputs, AuthAndSourceRows) {
  EXPECT_EQ(odometry_auth_row("", 0, "", "").status, Status::kWarn);
  EXPECT_NE(odometry_auth_row("", 0, "", "").detail.find("not authenticated"), std::string::npos);
  const CheckResult bad = odometry_auth_row("/k", 3, "group or other may access it (chmod 600)", "mode 0644");
  EXPECT_EQ(bad.status, Status::kFail);
  EXPECT_NE(bad.detail.find("mode 0644"), std::string::npos) << bad.detail;
  EXPECT_EQ(odometry_auth_row("/k", 0, "ok", "mode 0600, 32 bytes").status, Status::kPass);
  EXPECT_EQ(odometry_source_row("0.0.0.0", 0).status, Status::kWarn);
  EXPECT_EQ(odometry_source_row("127.0.0.1", 0).status, Status::kPass);
  EXPECT_NE(odometry_source_row("10.0.0.2", 5601).detail.find("10.0.0.2:5601"), std::string::npos);
  EXPECT_EQ(odometry_source_row("nope", 0).status, Status::kFail);
}

TEST(PreflightInputs, RowsFromTheConfig) {
  FakeRoot r;
  r.put("proc/net/route", kProcNetRoute);
  FlightConfig c;  // defaults: odometry on 127.0.0.1 from 127.0.0.1, no key; lidar.host_ip on no interface here
  auto rows = check_inputs(c, r.env());
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(row(rows, "odom_auth").status, Status::kWarn);
  EXPECT_EQ(row(rows, "odom_source").status, Status::kPass);
  EXPECT_EQ(row(rows, "odom_bind").status, Status::kPass) << row(rows, "odom_bind").detail;
  c.odometry.bind_ip = "0.0.0.0";
  c.odometry.source_ip = "0.0.0.0";
  fs::create_directories(r.root);
  const fs::path key = r.root / "odom.key";
  std::ofstream(key, std::ios::binary) << std::string(32, 'k');
  fs::permissions(key, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  c.odometry.key_file = key.string();
  rows = check_inputs(c, r.env());
  EXPECT_EQ(row(rows, "odom_auth").status, Status::kFail) << row(rows, "odom_auth").detail;
  EXPECT_NE(row(rows, "odom_auth").detail.find("mode 0640"), std::string::npos) << row(rows, "odom_auth").detail;
  EXPECT_EQ(row(rows, "odom_source").status, Status::kWarn);
  EXPECT_EQ(row(rows, "odom_bind").status, Status::kWarn);
  EXPECT_NE(row(rows, "odom_bind").detail.find("wan0,wlan0"), std::string::npos) << row(rows, "odom_bind").detail;
  fs::permissions(key, fs::perms::owner_read | fs::perms::owner_write);
  rows = check_inputs(c, r.env());
  EXPECT_EQ(row(rows, "odom_auth").status, Status::kPass) << row(rows, "odom_auth").detail;
  EXPECT_NE(row(rows, "odom_auth").detail.find("mode 0600, 32 bytes"), std::string::npos) << row(rows, "odom_auth").detail;
  // The group runs alone under --only, like the others.
  Request req;
  req.only = {"odom_auth"};
  req.env = r.env();
  const auto only = run(req);
  ASSERT_EQ(only.size(), 1u);
  EXPECT_EQ(only[0].name, "odom_auth");
  EXPECT_EQ(only[0].status, Status::kWarn);  // built-in defaults: no key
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
  EXPECT_DOUBLE_EQ(c.deploy.discovery_timeout_s, 10.0);  // room for a MID-360 booting with the computer
}

TEST(DeployConfig, BadDeployValuesNamed) {
  FlightConfig c;
  EXPECT_EQ(parse_flight_config("[deploy]\ncan_bitrate = 5\n", c), "deploy.can_bitrate: must be in [10000, 1000000] (got 5)");
  c = FlightConfig{};
  EXPECT_EQ(parse_flight_config("[deploy]\nlog_dir = \"rel\"\n", c), "deploy.log_dir: must be an absolute path");
  c = FlightConfig{};
  EXPECT_EQ(parse_flight_config("[deploy]\nbogus = 1\n", c), "deploy.bogus: unknown key");
}

}  // namespace
