#include "irbl/hal/ros/rosbag_reader.hpp"

#include "irbl/hal/ros/ros_msg_convert.hpp"

#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <map>
#include <optional>
#include <vector>

namespace irbl::hal::rosbridge {

struct RosbagReader::Impl {
  rosbag::Bag bag;
  std::optional<rosbag::View> view;
  rosbag::View::iterator it;
};

RosbagReader::RosbagReader() : impl_(std::make_unique<Impl>()) {}
RosbagReader::~RosbagReader() = default;

std::string RosbagReader::open(const std::string& path, const RosTopics& topics) {
  topics_ = topics;
  if (topics.cloud.empty()) return "rosbag: a cloud topic (sensor_msgs/PointCloud2) is required";
  if (topics.odom.empty()) return "rosbag: an odometry topic (nav_msgs/Odometry) is required";
  try {
    impl_->bag.open(path, rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    return "rosbag: cannot open '" + path + "': " + e.what();
  }
  // Every topic and its type, to check ours and name the alternatives when one is missing.
  std::map<std::string, std::string> types;
  {
    rosbag::View all(impl_->bag);
    for (const rosbag::ConnectionInfo* c : all.getConnections()) types[c->topic] = c->datatype;
  }
  auto listing = [&] {
    std::string s;
    for (const auto& [t, ty] : types) s += "\n  " + t + " [" + ty + "]";
    return s;
  };
  const std::pair<const std::string*, const char*> wanted[] = {
      {&topics.cloud, "sensor_msgs/PointCloud2"}, {&topics.odom, "nav_msgs/Odometry"}, {&topics.imu, "sensor_msgs/Imu"}};
  std::vector<std::string> names;
  for (const auto& [topic, type] : wanted) {
    if (topic->empty()) continue;
    const auto f = types.find(*topic);
    if (f == types.end()) return "rosbag: topic '" + *topic + "' not in '" + path + "'; its topics:" + listing();
    if (f->second != type) {
      return "rosbag: topic '" + *topic + "' is " + f->second + ", expected " + type;
    }
    names.push_back(*topic);
  }
  impl_->view.emplace(impl_->bag, rosbag::TopicQuery(names));
  impl_->it = impl_->view->begin();
  begin_ns_ = to_ns(impl_->view->getBeginTime());
  end_ns_ = to_ns(impl_->view->getEndTime());
  return {};
}

bool RosbagReader::at_end() const { return !impl_->view || impl_->it == impl_->view->end(); }

std::int64_t RosbagReader::next_time_ns() const { return at_end() ? end_ns_ : to_ns(impl_->it->getTime()); }

std::string RosbagReader::pump_until(std::int64_t t_ns, SampleSink& sink) {
  while (!at_end()) {
    const rosbag::MessageInstance& m = *impl_->it;
    const std::int64_t rec_ns = to_ns(m.getTime());
    if (rec_ns > t_ns) break;
    const std::string& topic = m.getTopic();
    try {
      if (topic == topics_.cloud) {
        const auto msg = m.instantiate<sensor_msgs::PointCloud2>();
        if (!msg) return "topic '" + topic + "': not a sensor_msgs/PointCloud2";
        LidarFrame* f = sink.begin_cloud();
        if (f) {  // else: every slot in use, counted by the queue
          const ConvertResult r = cloud_to_frame(*msg, f);
          if (!r.ok()) {
            sink.abort_cloud(f);
            return describe(r, topic);
          }
          stats_.points_capacity_dropped += r.capacity_dropped;
          stats_.points_invalid += r.invalid_points;
          sink.commit_cloud(f);
        }
        ++stats_.clouds;
      } else if (topic == topics_.odom) {
        const auto msg = m.instantiate<nav_msgs::Odometry>();
        if (!msg) return "topic '" + topic + "': not a nav_msgs/Odometry";
        OdometrySample s;
        const ConvertResult r = odometry_from_msg(*msg, topics_.twist, &s);
        if (!r.ok()) return describe(r, topic);
        sink.on_odometry(s);
        ++stats_.odometry;
      } else if (topic == topics_.imu) {
        const auto msg = m.instantiate<sensor_msgs::Imu>();
        if (!msg) return "topic '" + topic + "': not a sensor_msgs/Imu";
        ImuSample s;
        const ConvertResult r = imu_from_msg(*msg, &s);
        if (!r.ok()) return describe(r, topic);
        sink.on_imu(s);
        ++stats_.imu;
      }
    } catch (const std::exception& e) {  // truncated/corrupt record: librosbag throws
      return "topic '" + topic + "': cannot decode message: " + e.what();
    }
    ++impl_->it;
  }
  return {};
}

}  // namespace irbl::hal::rosbridge
