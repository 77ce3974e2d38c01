// Flight config: defaults are valid, every error names its key, presets map to the paper's FoVs.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include <cmath>
#include <numbers>

#include "flight_config.hpp"
#include "flight_config_keys.hpp"

namespace {

using irbl::app::FlightConfig;
using irbl::app::parse_flight_config;

TEST(FlightConfig, DefaultsAreValid) {
  FlightConfig c;
  EXPECT_EQ(irbl::app::validate_flight_config(c), "");
  EXPECT_EQ(parse_flight_config("", c), "");
}

TEST(FlightConfig, ReadsValuesAndPresets) {
  FlightConfig c;
  const std::string text = R"(
[rates.attitude]
rate_hz = 500
budget_us = 800
[cell]
d_u = 0.25
fov = "lim"
delta = 0.5
[lidar]
pitch_deg = -20
offset = [0.1, 0.0, 0.05]
[esc]
motor_count = 4
esc_index = [3, 2, 1, 0]
[failsafe]
lidar_silence_ms = 250
[mission]
goal = [10.0, -5.0, 2.0]
)";
  ASSERT_EQ(parse_flight_config(text, c), "");
  EXPECT_DOUBLE_EQ(c.attitude.rate_hz, 500);
  EXPECT_DOUBLE_EQ(c.cell_params.d_u, 0.25);
  EXPECT_DOUBLE_EQ(c.cell_params.delta, 0.5);
  EXPECT_DOUBLE_EQ(c.cell_params.fov.fx_deg, 180);
  EXPECT_DOUBLE_EQ(c.cell_params.fov.fz_deg, 59);
  EXPECT_DOUBLE_EQ(c.cell_params.fov.fa_deg, -20);
  EXPECT_DOUBLE_EQ(c.lidar.offset.x(), 0.1);
  EXPECT_EQ(c.esc.esc_index[0], 3);
  EXPECT_EQ(c.failsafe.lidar_silence_ns, 250'000'000);
  EXPECT_DOUBLE_EQ(c.lidar.discovery_timeout_s, 10.0);  // default: room for a MID-360 still booting
  EXPECT_DOUBLE_EQ(c.goal.y(), -5.0);
  EXPECT_TRUE(c.goal_set);  // --hal linux flies to it without --goal
  FlightConfig d;
  ASSERT_EQ(parse_flight_config("[mission]\n", d), "");
  EXPECT_FALSE(d.goal_set);  // the default goal is not a mission: --goal is then required
}

TEST(FlightConfig, OdometryInput) {
  FlightConfig c;
  EXPECT_EQ(c.odometry.bind_ip, "127.0.0.1");
  EXPECT_EQ(c.odometry.source_ip, "127.0.0.1");  // only the local odometry process, by default
  EXPECT_EQ(c.odometry.key_file, "");
  ASSERT_EQ(parse_flight_config("[odometry]\nbind_ip = \"10.1.0.2\"\nport = 5700\nsource_ip = \"10.1.0.7\"\n"
                                "source_port = 5601\nkey_file = \"/etc/irbl/odometry.key\"\n",
                                c),
            "");
  EXPECT_EQ(c.odometry.bind_ip, "10.1.0.2");
  EXPECT_EQ(c.odometry.port, 5700);
  EXPECT_EQ(c.odometry.source_ip, "10.1.0.7");
  EXPECT_EQ(c.odometry.source_port, 5601);
  EXPECT_EQ(c.odometry.key_file, "/etc/irbl/odometry.key");
}

TEST(FlightConfig, MountAndNeighbourModelReachThePipeline) {
  FlightConfig c;
  ASSERT_EQ(parse_flight_config("[cell]\ndelta = 1.0\n[lidar]\npitch_deg = -20\noffset = [0.1, 0.0, 0.05]\n", c), "");
  // Analytic: the sensor's forward axis points 20 deg below the body's horizon, at the offset.
  const irbl::pipeline::SensorMount m = irbl::app::sensor_mount(c.lidar);
  const irbl::Vec3 fwd = m.q * irbl::Vec3::UnitX();
  EXPECT_NEAR(fwd.z(), -std::sin(20.0 * std::numbers::pi / 180.0), 1e-12);
  EXPECT_NEAR(fwd.x(), std::cos(20.0 * std::numbers::pi / 180.0), 1e-12);
  EXPECT_NEAR((m.t - irbl::Vec3(0.1, 0.0, 0.05)).norm(), 0.0, 1e-12);
  // The neighbour model follows delta: CWVD radius, marker bias and a cluster filter wide enough
  // for any view of the 1 m marker sphere.
  const irbl::pipeline::PipelineConfig pc = irbl::app::pipeline_config(c, irbl::Vec3(5.0, 0.0, 2.0));
  EXPECT_DOUBLE_EQ(pc.neighbour_radius, 1.0);
  EXPECT_DOUBLE_EQ(pc.markers.marker_radius, 1.0);
  EXPECT_GE(pc.markers.max_cluster_extent, irbl::estimation::marker_sphere_extent(1.0));
  EXPECT_DOUBLE_EQ(pc.goal.x(), 5.0);
  EXPECT_LE(pc.waypoint.lookahead, pc.cell.r_s);
}

TEST(FlightConfig, CiriLineSeedReachesTheCell) {
  FlightConfig c;
  EXPECT_FALSE(irbl::app::pipeline_config(c, irbl::Vec3::Zero()).cell.ciri_line_seed);
  ASSERT_EQ(parse_flight_config("[cell]\nciri_line_seed = true\n", c), "");
  EXPECT_TRUE(irbl::app::pipeline_config(c, irbl::Vec3::Zero()).cell.ciri_line_seed);
}

TEST(FlightConfig, BlindNeighbourKeysReachThePipeline) {
  FlightConfig c;
  ASSERT_EQ(parse_flight_config("[cell]\nneighbour_escape_reach = 0.8\nunmet_step_cap = 0.7\nblind_neighbour_lead_s = 0.5\n"
                                "blind_neighbour_lead_max = 1.5\nblind_neighbour_margin_deg = 4\n",
                                c),
            "");
  const irbl::pipeline::PipelineConfig pc = irbl::app::pipeline_config(c, irbl::Vec3(5.0, 0.0, 2.0));
  EXPECT_DOUBLE_EQ(pc.cell.neighbour_escape_reach, 0.8);
  EXPECT_DOUBLE_EQ(pc.cell.unmet_step_cap, 0.7);
  EXPECT_DOUBLE_EQ(pc.blind_neighbour_lead_s, 0.5);
  EXPECT_DOUBLE_EQ(pc.blind_neighbour_lead_max, 1.5);
  EXPECT_DOUBLE_EQ(pc.blind_neighbour_margin_deg, 4.0);
  // Defaults pass through unchanged.
  FlightConfig d;
  const irbl::pipeline::PipelineConfig pd = irbl::app::pipeline_config(d, irbl::Vec3::Zero());
  EXPECT_DOUBLE_EQ(pd.blind_neighbour_lead_s, irbl::pipeline::PipelineConfig{}.blind_neighbour_lead_s);
  EXPECT_DOUBLE_EQ(pd.cell.neighbour_escape_reach, irbl::cell::CellParams{}.neighbour_escape_reach);
}

TEST(FlightConfig, TheLidarWindowBoundsTheCell) {
  // The band the pipeline derives (cell::SensorBand::from_mount of the mount and the window),
  // against the analytic one, within the 0.25 deg sampling of from_mount.
  auto band = [](const FlightConfig& c) {
    const irbl::pipeline::PipelineConfig pc = irbl::app::pipeline_config(c, irbl::Vec3(5.0, 0.0, 2.0));
    EXPECT_TRUE(pc.cell_within_sensor_window);
    return irbl::cell::SensorBand::from_mount(irbl::app::sensor_mount(c.lidar).q, pc.sensor_elevation_min_deg,
                                              pc.sensor_elevation_max_deg);
  };
  // Default: the upright MID-360, -7..52 deg.
  FlightConfig up;
  ASSERT_EQ(parse_flight_config("", up), "");
  EXPECT_NEAR(band(up).elevation_min_deg, -7.0, 0.25);
  EXPECT_NEAR(band(up).elevation_max_deg, 52.0, 0.25);
  // Hung upside down (the paper's platforms): e -> -e, so -52..7 deg.
  FlightConfig inv;
  ASSERT_EQ(parse_flight_config("[lidar]\nroll_deg = 180\n", inv), "");
  const irbl::Vec3 up_axis = irbl::app::sensor_mount(inv.lidar).q * irbl::Vec3::UnitZ();
  EXPECT_NEAR(up_axis.z(), -1.0, 1e-12);
  EXPECT_NEAR(band(inv).elevation_min_deg, -52.0, 0.25);
  EXPECT_NEAR(band(inv).elevation_max_deg, 7.0, 0.25);
  // Another sensor's window passes through.
  FlightConfig other;
  ASSERT_EQ(parse_flight_config("[lidar]\nwindow_min_deg = -15\nwindow_max_deg = 15\n", other), "");
  EXPECT_NEAR(band(other).elevation_min_deg, -15.0, 0.25);
  EXPECT_NEAR(band(other).elevation_max_deg, 15.0, 0.25);
  // The map's early-stopping free beams reach the pipeline's local map (on by default, as the
  // simulator's pipeline has them; false gives whole beams).
  EXPECT_TRUE(irbl::app::pipeline_config(up, irbl::Vec3(5.0, 0.0, 2.0)).local_map.early_stop_free_beams);
  EXPECT_TRUE(irbl::pipeline::default_local_map().early_stop_free_beams);
  FlightConfig whole;
  ASSERT_EQ(parse_flight_config("[map]\nearly_stop_free_beams = false\n", whole), "");
  EXPECT_FALSE(irbl::app::pipeline_config(whole, irbl::Vec3(5.0, 0.0, 2.0)).local_map.early_stop_free_beams);
  // Off: the FoV preset alone.
  FlightConfig off;
  ASSERT_EQ(parse_flight_config("[lidar]\ncell_within_window = false\n", off), "");
  EXPECT_FALSE(irbl::app::pipeline_config(off, irbl::Vec3(5.0, 0.0, 2.0)).cell_within_sensor_window);
}

TEST(FlightConfig, ErrorsNameTheKey) {
  struct Case {
    const char* text;
    const char* key;
  };
  const Case cases[] = {
      {"[cell]\nd_u = -1.0\n", "cell.d_u"},
      {"[cell]\nd_uu = 1.0\n", "cell.d_uu: unknown key"},
      {"[cell]\nfov = \"wide\"\n", "cell.fov"},
      {"[cell]\nfov = [180, 59]\n", "cell.fov"},
      {"[rates.position]\nrate_hz = 100\nbudget_us = 20000\n", "rates.position.budget_us"},
      {"[rates.map]\nrate_hz = \"fast\"\n", "rates.map.rate_hz"},
      {"[esc]\nmotor_count = 12\n", "esc.motor_count"},
      {"[lidar]\npoint_port = 70000\n", "lidar.point_port"},
      {"[lidar]\nroll_deg = 200\n", "lidar.roll_deg"},
      {"[lidar]\ndiscovery_timeout_s = 0\n", "lidar.discovery_timeout_s: must be in (0, 120]"},
      {"[lidar]\ndiscovery_timeout_s = nan\n", "lidar.discovery_timeout_s"},
      {"[map]\nearly_stop = true\n", "map.early_stop: unknown key"},
      {"[lidar]\nwindow_min_deg = 10\nwindow_max_deg = 5\n", "lidar.window_min_deg"},
      {"[lidar]\npitch_deg = 20\nwindow_max_deg = 10\n", "lidar.cell_within_window"},
      {"[failsafe]\nmax_consecutive_misses = 0\n", "failsafe.max_consecutive_misses"},
      {"[mission]\ngoal = [1, 2, nan]\n", "mission.goal"},
      {"[bogus]\nx = 1\n", "bogus: unknown key"},
      {"[odometry]\nbind_ip = \"localhost\"\n", "odometry.bind_ip: must be an IPv4 address"},
      {"[odometry]\nsource_ip = \"10.0.0\"\n", "odometry.source_ip: must be an IPv4 address"},
      {"[odometry]\nsource_port = 70000\n", "odometry.source_port"},
      {"[odometry]\nport = 0\n", "odometry.port"},
      {"[odometry]\nkey_file = \"odom.key\"\n", "odometry.key_file: must be an absolute path"},
      {"[cell\n", "syntax error at line 1"},
  };
  for (const Case& cs : cases) {
    FlightConfig c;
    const std::string err = parse_flight_config(cs.text, c);
    EXPECT_NE(err.find(cs.key), std::string::npos) << "input: " << cs.text << " error: " << err;
  }
}

TEST(FlightConfig, SyntaxErrorsStayOnOneLine) {
  // toml++ quotes the text it choked on, here a newline: the error must still be one line.
  FlightConfig c;
  const std::string err = parse_flight_config("[lidar]\nrequire_crc = t\n", c);
  EXPECT_NE(err.find("syntax error at line 2"), std::string::npos) << err;
  EXPECT_EQ(err.find('\n'), std::string::npos) << err;
  EXPECT_NE(err.find("\\n"), std::string::npos) << err;  // shown escaped
}

TEST(FlightConfig, NonAsciiOnlyInComments) {
  // Debian's toml++ 3.3.0 hits __builtin_unreachable() on some non-ASCII code points after a value
  // (as the fuzzer found: U+031B, U+FEE5): they are refused outside comments before it parses.
  FlightConfig c;
  EXPECT_EQ(parse_flight_config("# \u03b4 = 0.2 m\n[cell]\ndelta = 0.2  # \u03b4, the robot radius\n", c), "");
  EXPECT_DOUBLE_EQ(c.cell_params.delta, 0.2);
  const std::string found("l = [779-ml\0\0\0\xcc\x9binterfin_samp|es9-min_samples = .5]\n", 52);
  const struct {
    std::string text;
    const char* error;
  } cases[] = {
      {found, "config: line 1: non-ASCII character outside a comment"},
      {"\xef\xbb\xa5", "config: line 1: non-ASCII"},
      {"[cell]\nd_u = 0.5\u031b\n", "config: line 2: non-ASCII"},
      {"[deploy]\nlog_dir = \"/var/log/#\u00e9\"\n", "config: line 2: non-ASCII"},  // '#' in a string
      {"[esc]\ninterface = '''\ncan\u00a7'''\n", "config: line 3: non-ASCII"},
      {"s = \"\"\"\\\n\u00a7\"\"\"\n", "config: line 2: non-ASCII"},  // after a line-ending backslash
  };
  for (const auto& cs : cases) {
    FlightConfig d;
    EXPECT_EQ(parse_flight_config(cs.text, d).rfind(cs.error, 0), 0u) << cs.text;
  }
}

TEST(FlightConfig, OutOfRangeNumbersAreRefusedNotConverted) {
  // A duration becomes int64 ns and an integer an int: NaN, infinities and values past either
  // range must be an error naming the key, never a conversion (undefined, or wrapping to a valid
  // looking value such as 4294967376 -> priority 80).
  const char* cases[][2] = {
      {"[failsafe]\nlidar_silence_ms = 1e306\n", "failsafe.lidar_silence_ms"},
      {"[failsafe]\nimu_silence_ms = nan\n", "failsafe.imu_silence_ms"},
      {"[failsafe]\nesc_silence_ms = inf\n", "failsafe.esc_silence_ms"},
      {"[failsafe]\nland_duration_ms = -1.0\n", "failsafe.land_duration_ms"},
      {"[rates.attitude]\npriority = 4294967376\n", "rates.attitude.priority"},
      {"[esc]\nnode_id = -4294967196\n", "esc.node_id"},
      {"[esc]\nesc_index = [4294967296, 1, 2, 3]\n", "esc.esc_index"},
  };
  for (const auto& [text, key] : cases) {
    FlightConfig c;
    const std::string err = parse_flight_config(text, c);
    EXPECT_NE(err.find(key), std::string::npos) << "input: " << text << " error: " << err;
  }
  FlightConfig c;
  ASSERT_EQ(parse_flight_config("[failsafe]\nhover_before_land_ms = 0\nland_duration_ms = 1e9\n", c), "");
  EXPECT_EQ(c.failsafe.land_duration_ns, 1'000'000'000'000'000);
}

// The key table drives reading and ranges: every key of every section parses with its default
// written back (so the reference's defaults are what the reader takes), a range is enforced from
// the file and from code alike, and two motors on one RawCommand slot are a config error.
TEST(FlightConfig, KeyTableRangesAndDuplicateEscSlots) {
  FlightConfig c;
  c.lidar.point_port = 0;
  EXPECT_EQ(irbl::app::validate_flight_config(c).rfind("lidar.point_port: must be in [1, 65535] (got 0)", 0), 0u);
  FlightConfig d;
  EXPECT_EQ(parse_flight_config("[rates.attitude]\ncpu = -2\n", d).rfind("rates.attitude.cpu: must be in [-1, 1023]", 0), 0u);
  FlightConfig e;
  EXPECT_EQ(parse_flight_config("[esc]\nesc_index = [0, 1, 1, 3]\n", e),
            "esc.esc_index: motors 1 and 2 share RawCommand slot 1");
  FlightConfig f;
  EXPECT_EQ(parse_flight_config("[esc]\nmotor_count = 2\nesc_index = [0, 1, 1, 1]\n", f), "") << "unused slots";
  FlightConfig g;
  EXPECT_EQ(parse_flight_config("rates = 3\n", g), "rates: must be a table");
  EXPECT_EQ(parse_flight_config("[rates.fast]\nrate_hz = 1\n", g), "rates.fast: unknown key");
}

// docs/config-reference.md is what the table generates (`make config-reference` rewrites it).
TEST(FlightConfig, ReferenceDocIsCurrent) {
  std::ifstream f(IRBL_DOCS_DIR "/config-reference.md");
  ASSERT_TRUE(f) << "docs/config-reference.md missing: make config-reference";
  const std::string doc((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_EQ(doc, irbl::app::config_reference_markdown()) << "docs/config-reference.md is stale: make config-reference";
  for (const char* key : {"| `d_u` |", "| `esc_index` |", "## [rates.planner]", "| `land_duration_ms` |"}) {
    EXPECT_NE(doc.find(key), std::string::npos) << key;
  }
}

}  // namespace
