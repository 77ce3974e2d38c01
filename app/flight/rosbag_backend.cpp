#include "rosbag_backend.hpp"

#include <atomic>
#include <cstdio>
#include <thread>

#include "irbl/hal/ros/rosbag_reader.hpp"
#include "irbl/support/spsc_queue.hpp"
#include "irbl/support/triple_buffer.hpp"

namespace irbl::app {
namespace {

using namespace hal::rosbridge;

constexpr std::size_t kFrameSlots = 4;

// Latest odometry for one rate group (one writer: the replay thread; one reader: that group).
class OdomReader final : public hal::OdometrySource {
 public:
  TripleBuffer<hal::OdometrySample> buf;
  std::atomic<std::int64_t> last_ns{0};
  bool poll(hal::OdometrySample& out) override {
    if (!buf.update()) return false;
    out = buf.read();
    return true;
  }
  [[nodiscard]] std::int64_t last_sample_ns() const override { return last_ns.load(std::memory_order_relaxed); }
};

class ImuQueue final : public hal::ImuSource {
 public:
  SpscQueue<hal::ImuSample, 4096> q;
  std::atomic<std::int64_t> last_ns{0};
  bool poll(hal::ImuSample& out) override { return q.try_pop(out) == ContainerStatus::kOk; }
  [[nodiscard]] std::int64_t last_sample_ns() const override { return last_ns.load(std::memory_order_relaxed); }
};

// ESC commands computed from the bag's IMU go nowhere: counted, and "telemetry" reports the bus
// alive at the last command (there are no motors to lose).
class LoopbackEscBus final : public hal::EscBus {
 public:
  std::atomic<std::uint64_t> sent{0};
  std::atomic<std::int64_t> last_ns{0};
  hal::EscSendStatus send(const hal::EscCommand& cmd) override {
    sent.fetch_add(1, std::memory_order_relaxed);
    last_ns.store(cmd.stamp_ns, std::memory_order_relaxed);
    return hal::EscSendStatus::kQueued;
  }
  [[nodiscard]] hal::EscTelemetry telemetry(std::uint8_t motor) const override {
    hal::EscTelemetry t;
    if (motor < 4) t.stamp_ns = last_ns.load(std::memory_order_relaxed);
    return t;
  }
};

// LiDAR frames: the replay thread fills a free slot and queues its index; the map group takes
// the newest ready one and gives older ones (stale, counted) and released ones back.
class FrameHandoff final : public hal::LidarSource {
 public:
  FrameHandoff() : frames_(std::make_unique<hal::LidarFrame[]>(kFrameSlots)) {
    for (std::uint8_t i = 0; i < kFrameSlots; ++i) (void)free_.try_push(i);
  }
  // Replay thread.
  hal::LidarFrame* begin() {
    std::uint8_t i = 0;
    if (free_.try_pop(i) != ContainerStatus::kOk) {
      dropped.fetch_add(1, std::memory_order_relaxed);
      return nullptr;
    }
    return &frames_[i];
  }
  void commit(hal::LidarFrame* f) {
    last_ns_.store(f->stamp_ns, std::memory_order_relaxed);
    (void)ready_.try_push(index(f));
  }
  void abort(hal::LidarFrame* f) { (void)free_back_.try_push(index(f)); }
  // Replay thread: slots the replay itself gave back (abort) return to the free list.
  void recycle() {
    std::uint8_t i = 0;
    while (free_back_.try_pop(i) == ContainerStatus::kOk) (void)free_.try_push(i);
  }
  // Map group.
  const hal::LidarFrame* acquire_frame() override {
    std::uint8_t i = 0, newest = 0;
    bool got = false;
    while (ready_.try_pop(i) == ContainerStatus::kOk) {
      if (got) {
        (void)free_.try_push(newest);
        stale.fetch_add(1, std::memory_order_relaxed);
      }
      newest = i;
      got = true;
    }
    return got ? &frames_[newest] : nullptr;
  }
  void release_frame(const hal::LidarFrame* f) override { (void)free_.try_push(index(f)); }
  [[nodiscard]] std::int64_t last_frame_ns() const override { return last_ns_.load(std::memory_order_relaxed); }
  std::atomic<std::uint64_t> dropped{0}, stale{0};

 private:
  std::uint8_t index(const hal::LidarFrame* f) const { return static_cast<std::uint8_t>(f - frames_.get()); }
  std::unique_ptr<hal::LidarFrame[]> frames_;
  // free_: pushed by the map group (release, stale), popped by the replay thread. The replay
  // thread's own returns go through free_back_ so each queue keeps one producer.
  SpscQueue<std::uint8_t, 8> free_, ready_, free_back_;
  std::atomic<std::int64_t> last_ns_{0};
};

// First odometry sample of the bag (for the mission's start and the map origin).
struct FirstOdometry final : SampleSink {
  bool found = false;
  hal::OdometrySample s;
  hal::LidarFrame* begin_cloud() override { return nullptr; }
  void commit_cloud(hal::LidarFrame*) override {}
  void abort_cloud(hal::LidarFrame*) override {}
  void on_imu(const hal::ImuSample&) override {}
  void on_odometry(const hal::OdometrySample& o) override {
    if (!found) s = o;
    found = true;
  }
};

class RosbagBackend final : public FlightBackend, private SampleSink {
 public:
  RosbagBackend(const RosbagBackendOptions& o, const hal::Clock& clock) : opt_(o), clock_(clock) {}

  std::string init() {
    if (opt_.bag.empty()) return "--hal replay needs --rosbag FILE";
    Vec3 goal;
    char tail = 0;
    if (std::sscanf(opt_.goal.c_str(), "%lf,%lf,%lf%c", &goal.x(), &goal.y(), &goal.z(), &tail) != 3) {
      return "--rosbag needs --goal X,Y,Z (the goal in the odometry frame)";
    }
    topics_ = RosTopics{opt_.cloud_topic, opt_.odom_topic, opt_.imu_topic,
                        opt_.twist == "parent" ? TwistFrame::kParent : TwistFrame::kChild};
    {
      RosbagReader probe;
      std::string err = probe.open(opt_.bag, topics_);
      if (!err.empty()) return err;
      FirstOdometry first;
      while (!first.found && !probe.at_end()) {
        err = probe.pump_until(probe.next_time_ns(), first);
        if (!err.empty()) return err;
      }
      if (!first.found) return "bag '" + opt_.bag + "' has no odometry on " + opt_.odom_topic;
      mission_.start = first.s.position;
    }
    mission_.goal = goal;
    const Vec3 mid = 0.5 * (mission_.start + goal);
    mission_.global_map_origin = Vec3(mid.x() - 50.0, mid.y() - 50.0, mission_.start.z() - 3.0);
    mission_.external_neighbours = false;  // other robots come from the bag's LiDAR markers
    return reader_.open(opt_.bag, topics_);
  }

  [[nodiscard]] const char* name() const override { return "replay-rosbag"; }
  [[nodiscard]] const char* vehicle() const override { return opt_.imu_topic.empty() ? "none" : "loopback-esc"; }
  [[nodiscard]] FlightMission mission() const override { return mission_; }
  hal::LidarSource& lidar() override { return frames_; }
  hal::OdometrySource& odometry(std::size_t reader) override { return odom_[reader < kOdometryReaders ? reader : 0]; }
  hal::ImuSource* imu() override { return opt_.imu_topic.empty() ? nullptr : &imu_; }
  hal::EscBus* esc() override { return opt_.imu_topic.empty() ? nullptr : &esc_; }

  void start() override {
    offset_ns_ = clock_.now_ns() - reader_.begin_ns();
    running_ = true;
    thread_ = std::thread([this] { replay_loop(); });
  }
  void stop() override {
    running_ = false;
    if (thread_.joinable()) thread_.join();
    if (!error_.empty()) std::fprintf(stderr, "irbl-flight: rosbag replay stopped: %s\n", error_.c_str());
  }
  [[nodiscard]] bool finished() const override { return finished_.load(); }
  void report(nlohmann::json& rep) const override {
    const RosInputStats& s = reader_.stats();
    rep["rosbag"] = {{"file", opt_.bag},
                     {"topics", {{"cloud", topics_.cloud}, {"odom", topics_.odom}, {"imu", topics_.imu}}},
                     {"clouds", s.clouds},
                     {"odometry", s.odometry},
                     {"imu", s.imu},
                     {"points_capacity_dropped", s.points_capacity_dropped},
                     {"points_invalid", s.points_invalid},
                     {"frames_dropped", frames_.dropped.load()},
                     {"frames_stale", frames_.stale.load()},
                     {"imu_dropped", imu_dropped_},
                     {"esc_commands", esc_.sent.load()},
                     {"error", error_}};
  }

 private:
  // Replay thread: everything recorded up to "now" in bag time, then a short sleep.
  void replay_loop() {
    while (running_ && !reader_.at_end()) {
      frames_.recycle();
      const std::string err = reader_.pump_until(clock_.now_ns() - offset_ns_, *this);
      if (!err.empty()) {
        error_ = err;  // bad field: stop the replay (the failsafe sees the sensors fall silent)
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    finished_ = true;
  }
  // SampleSink (replay thread): restamp into the monotonic clock and hand off.
  hal::LidarFrame* begin_cloud() override { return frames_.begin(); }
  void commit_cloud(hal::LidarFrame* f) override {
    f->stamp_ns += offset_ns_;
    frames_.commit(f);
  }
  void abort_cloud(hal::LidarFrame* f) override { frames_.abort(f); }
  void on_imu(const hal::ImuSample& s) override {
    hal::ImuSample t = s;
    t.stamp_ns += offset_ns_;
    if (imu_.q.try_push(t) != ContainerStatus::kOk) ++imu_dropped_;
    imu_.last_ns.store(t.stamp_ns, std::memory_order_relaxed);
  }
  void on_odometry(const hal::OdometrySample& s) override {
    for (OdomReader& r : odom_) {
      r.buf.write_slot() = s;
      r.buf.write_slot().stamp_ns += offset_ns_;
      r.last_ns.store(s.stamp_ns + offset_ns_, std::memory_order_relaxed);
      r.buf.publish();
    }
  }

  RosbagBackendOptions opt_;
  const hal::Clock& clock_;
  RosTopics topics_;
  FlightMission mission_;
  RosbagReader reader_;
  FrameHandoff frames_;
  OdomReader odom_[kOdometryReaders];
  ImuQueue imu_;
  LoopbackEscBus esc_;
  std::uint64_t imu_dropped_ = 0;
  std::int64_t offset_ns_ = 0;
  std::atomic<bool> running_{false}, finished_{false};
  std::thread thread_;
  std::string error_;
};

}  // namespace

void add_rosbag_options(CLI::App& cli, RosbagBackendOptions& o) {
  cli.add_option("--rosbag", o.bag, "replay: ROS 1 bag to fly on (Point-LIO odometry + Livox PointCloud2 [+ IMU])");
  cli.add_option("--cloud-topic", o.cloud_topic, "replay: sensor_msgs/PointCloud2 topic");
  cli.add_option("--odom-topic", o.odom_topic, "replay: nav_msgs/Odometry topic");
  cli.add_option("--imu-topic", o.imu_topic, "replay: sensor_msgs/Imu topic (optional; runs the attitude group)");
  cli.add_option("--goal", o.goal, "replay: goal X,Y,Z in the odometry frame");
  cli.add_option("--twist", o.twist, "replay: odometry twist frame, child (nav_msgs) | parent")
      ->check(CLI::IsMember({"child", "parent"}));
}

std::unique_ptr<FlightBackend> make_rosbag_backend(const RosbagBackendOptions& o, const hal::Clock& clock,
                                                   std::string& err) {
  auto b = std::make_unique<RosbagBackend>(o, clock);
  err = b->init();
  if (!err.empty()) return nullptr;
  return b;
}

}  // namespace irbl::app
