#include "irbl/hal/ros/ros_msg_convert.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace irbl::hal::rosbridge {
namespace {

using sensor_msgs::PointField;

// Bytes of one element of a PointField datatype (sensor_msgs/PointField constants).
std::uint32_t datatype_size(std::uint8_t t) {
  switch (t) {
    case PointField::INT8:
    case PointField::UINT8:
      return 1;
    case PointField::INT16:
    case PointField::UINT16:
      return 2;
    case PointField::INT32:
    case PointField::UINT32:
    case PointField::FLOAT32:
      return 4;
    case PointField::FLOAT64:
      return 8;
    default:
      return 0;
  }
}

template <typename T>
T load(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

double read_as_double(const std::uint8_t* p, std::uint8_t t) {
  switch (t) {
    case PointField::INT8: return load<std::int8_t>(p);
    case PointField::UINT8: return load<std::uint8_t>(p);
    case PointField::INT16: return load<std::int16_t>(p);
    case PointField::UINT16: return load<std::uint16_t>(p);
    case PointField::INT32: return load<std::int32_t>(p);
    case PointField::UINT32: return load<std::uint32_t>(p);
    case PointField::FLOAT32: return static_cast<double>(load<float>(p));
    case PointField::FLOAT64: return load<double>(p);
    default: return std::nan("");
  }
}

struct FieldRef {
  bool present = false;
  std::uint32_t offset = 0;
  std::uint8_t type = 0;
};

const PointField* find_field(const sensor_msgs::PointCloud2& m, const char* name) {
  for (const auto& f : m.fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

ConvertResult fail(MsgError e, const char* field, const char* detail) {
  ConvertResult r;
  r.error = e;
  r.field = field;
  r.detail = detail;
  return r;
}

// Checks a present field: readable datatype, count >= 1, inside point_step.
ConvertResult check_field(const PointField& f, std::uint32_t point_step, const char* name, bool float_only, FieldRef* out) {
  const std::uint32_t sz = datatype_size(f.datatype);
  if (sz == 0 || f.count < 1) return fail(MsgError::kBadFieldType, name, "unknown PointField datatype or count 0");
  if (float_only && f.datatype != PointField::FLOAT32 && f.datatype != PointField::FLOAT64) {
    return fail(MsgError::kBadFieldType, name, "must be FLOAT32 or FLOAT64");
  }
  if (static_cast<std::uint64_t>(f.offset) + sz > point_step) {
    return fail(MsgError::kBadLayout, name, "offset + size beyond point_step");
  }
  out->present = true;
  out->offset = f.offset;
  out->type = f.datatype;
  return {};
}

bool finite3(const geometry_msgs::Vector3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

const char* to_string(MsgError e) {
  switch (e) {
    case MsgError::kOk: return "ok";
    case MsgError::kMissingField: return "missing";
    case MsgError::kBadFieldType: return "bad type";
    case MsgError::kBadLayout: return "bad layout";
    case MsgError::kBigEndian: return "big-endian not supported";
    case MsgError::kNonFinite: return "not finite";
    case MsgError::kBadQuaternion: return "not a unit quaternion";
    case MsgError::kTimeOutOfRange: return "time out of range";
  }
  return "?";
}

std::string describe(const ConvertResult& r, const std::string& topic) {
  std::string s = "topic '" + topic + "': field '" + r.field + "' " + to_string(r.error);
  if (r.detail && *r.detail) s += std::string(" (") + r.detail + ")";
  return s;
}

std::int64_t to_ns(const ros::Time& t) {
  return static_cast<std::int64_t>(t.sec) * 1'000'000'000 + static_cast<std::int64_t>(t.nsec);
}
ros::Time from_ns(std::int64_t ns) {
  ros::Time t;
  t.sec = static_cast<std::uint32_t>(ns / 1'000'000'000);
  t.nsec = static_cast<std::uint32_t>(ns % 1'000'000'000);
  return t;
}

ConvertResult cloud_to_frame(const sensor_msgs::PointCloud2& m, LidarFrame* out) {
  out->stamp_ns = to_ns(m.header.stamp);
  out->count = 0;
  out->dropped = 0;
  if (m.is_bigendian) return fail(MsgError::kBigEndian, "is_bigendian", "only little-endian clouds are read");
  const std::uint64_t n = static_cast<std::uint64_t>(m.width) * m.height;
  if (m.point_step == 0 && n > 0) return fail(MsgError::kBadLayout, "point_step", "0 with points present");
  if (m.height > 1 && static_cast<std::uint64_t>(m.row_step) < static_cast<std::uint64_t>(m.width) * m.point_step) {
    return fail(MsgError::kBadLayout, "row_step", "smaller than width * point_step");
  }
  const std::uint64_t row_step = m.height > 1 ? m.row_step : static_cast<std::uint64_t>(m.width) * m.point_step;
  if (m.data.size() < row_step * m.height) {
    return fail(MsgError::kBadLayout, "data", "shorter than height * row_step");
  }

  FieldRef x, y, z, refl, tag, time;
  const char* names[3] = {"x", "y", "z"};
  FieldRef* xyz[3] = {&x, &y, &z};
  for (int i = 0; i < 3; ++i) {
    const PointField* f = find_field(m, names[i]);
    if (!f) return fail(MsgError::kMissingField, names[i], "x, y, z are required");
    if (ConvertResult r = check_field(*f, m.point_step, names[i], true, xyz[i]); !r.ok()) return r;
  }
  const char* refl_name = "intensity";
  const PointField* rf = find_field(m, "intensity");
  if (!rf) {
    rf = find_field(m, "reflectivity");
    refl_name = "reflectivity";
  }
  if (!rf) return fail(MsgError::kMissingField, "intensity", "need intensity or reflectivity (robot markers)");
  if (ConvertResult r = check_field(*rf, m.point_step, refl_name, false, &refl); !r.ok()) return r;
  if (const PointField* f = find_field(m, "tag")) {
    if (ConvertResult r = check_field(*f, m.point_step, "tag", false, &tag); !r.ok()) return r;
  }
  // Per-point time: first known layout present (see header).
  enum class TimeKind : std::uint8_t { kNone, kAbsNs, kRelNs, kRelS } time_kind = TimeKind::kNone;
  const char* time_name = "";
  struct Candidate {
    const char* name;
    TimeKind kind;
    std::uint8_t type;
  };
  static constexpr Candidate kTimes[] = {{"timestamp", TimeKind::kAbsNs, PointField::FLOAT64},
                                         {"offset_time", TimeKind::kRelNs, PointField::UINT32},
                                         {"t", TimeKind::kRelNs, PointField::UINT32},
                                         {"time", TimeKind::kRelS, PointField::FLOAT32}};
  for (const Candidate& c : kTimes) {
    const PointField* f = find_field(m, c.name);
    if (!f) continue;
    if (f->datatype != c.type) return fail(MsgError::kBadFieldType, c.name, "unexpected datatype for this time layout");
    if (ConvertResult r = check_field(*f, m.point_step, c.name, false, &time); !r.ok()) return r;
    time_kind = c.kind;
    time_name = c.name;
    break;
  }

  ConvertResult res;
  const double stamp = static_cast<double>(out->stamp_ns);
  for (std::uint32_t row = 0; row < m.height; ++row) {
    const std::uint8_t* base = m.data.data() + row * row_step;
    for (std::uint32_t col = 0; col < m.width; ++col) {
      const std::uint8_t* p = base + static_cast<std::uint64_t>(col) * m.point_step;
      const double px = read_as_double(p + x.offset, x.type);
      const double py = read_as_double(p + y.offset, y.type);
      const double pz = read_as_double(p + z.offset, z.type);
      if (!std::isfinite(px) || !std::isfinite(py) || !std::isfinite(pz)) {
        ++res.invalid_points;  // organised clouds mark missing returns with NaN
        continue;
      }
      if (out->count >= cap::kMaxScanPoints) {
        ++res.capacity_dropped;
        continue;
      }
      double dt = 0.0;
      switch (time_kind) {
        case TimeKind::kNone: break;
        case TimeKind::kAbsNs: dt = read_as_double(p + time.offset, time.type) - stamp; break;
        case TimeKind::kRelNs: dt = read_as_double(p + time.offset, time.type); break;
        case TimeKind::kRelS: dt = read_as_double(p + time.offset, time.type) * 1e9; break;
      }
      // A frame spans 100 ms; more than 1 s away from its stamp means a wrong unit or epoch.
      if (!(std::fabs(dt) <= 1e9)) {
        return fail(MsgError::kTimeOutOfRange, time_name, "point time more than 1 s from header.stamp");
      }
      const double r = read_as_double(p + refl.offset, refl.type);
      LidarPoint& lp = out->points[out->count++];
      lp.x = static_cast<float>(px);
      lp.y = static_cast<float>(py);
      lp.z = static_cast<float>(pz);
      lp.reflectivity = static_cast<std::uint8_t>(std::isfinite(r) ? std::clamp(std::lround(r), 0L, 255L) : 0L);
      lp.tag = tag.present ? static_cast<std::uint8_t>(read_as_double(p + tag.offset, tag.type)) : 0;
      lp.dt_ns = static_cast<std::int32_t>(std::llround(dt));
    }
  }
  out->dropped = res.capacity_dropped + res.invalid_points;
  return res;
}

void frame_to_cloud(const LidarFrame& f, const std::string& frame_id, sensor_msgs::PointCloud2* m) {
  m->header.stamp = from_ns(f.stamp_ns);
  m->header.frame_id = frame_id;
  m->height = 1;
  m->width = f.count;
  m->is_bigendian = false;
  m->is_dense = true;
  m->point_step = 26;
  m->row_step = m->point_step * f.count;
  m->fields.resize(7);
  const struct {
    const char* name;
    std::uint32_t offset;
    std::uint8_t type;
  } layout[7] = {{"x", 0, PointField::FLOAT32},          {"y", 4, PointField::FLOAT32},
                 {"z", 8, PointField::FLOAT32},          {"intensity", 12, PointField::FLOAT32},
                 {"tag", 16, PointField::UINT8},         {"line", 17, PointField::UINT8},
                 {"timestamp", 18, PointField::FLOAT64}};
  for (int i = 0; i < 7; ++i) {
    m->fields[static_cast<std::size_t>(i)].name = layout[i].name;
    m->fields[static_cast<std::size_t>(i)].offset = layout[i].offset;
    m->fields[static_cast<std::size_t>(i)].datatype = layout[i].type;
    m->fields[static_cast<std::size_t>(i)].count = 1;
  }
  m->data.resize(static_cast<std::size_t>(m->row_step));
  std::uint8_t* p = m->data.data();
  for (std::uint32_t i = 0; i < f.count; ++i, p += m->point_step) {
    const LidarPoint& lp = f.points[i];
    const float refl = lp.reflectivity;
    const std::uint8_t line = 0;
    const double ts = static_cast<double>(f.stamp_ns + lp.dt_ns);  // exact below 2^53 ns (~104 days)
    std::memcpy(p + 0, &lp.x, 4);
    std::memcpy(p + 4, &lp.y, 4);
    std::memcpy(p + 8, &lp.z, 4);
    std::memcpy(p + 12, &refl, 4);
    std::memcpy(p + 16, &lp.tag, 1);
    std::memcpy(p + 17, &line, 1);
    std::memcpy(p + 18, &ts, 8);
  }
}

ConvertResult imu_from_msg(const sensor_msgs::Imu& m, ImuSample* out) {
  if (!finite3(m.angular_velocity)) return fail(MsgError::kNonFinite, "angular_velocity", "rad/s, must be finite");
  if (!finite3(m.linear_acceleration)) return fail(MsgError::kNonFinite, "linear_acceleration", "m/s^2, must be finite");
  out->stamp_ns = to_ns(m.header.stamp);
  out->gyro = Vec3(m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z);
  out->accel = Vec3(m.linear_acceleration.x, m.linear_acceleration.y, m.linear_acceleration.z);
  return {};
}

void imu_to_msg(const ImuSample& s, const std::string& frame_id, sensor_msgs::Imu* m) {
  m->header.stamp = from_ns(s.stamp_ns);
  m->header.frame_id = frame_id;
  m->orientation.w = 1.0;
  m->orientation_covariance[0] = -1.0;  // "orientation not provided" (sensor_msgs/Imu)
  m->angular_velocity.x = s.gyro.x();
  m->angular_velocity.y = s.gyro.y();
  m->angular_velocity.z = s.gyro.z();
  m->linear_acceleration.x = s.accel.x();
  m->linear_acceleration.y = s.accel.y();
  m->linear_acceleration.z = s.accel.z();
}

ConvertResult odometry_from_msg(const nav_msgs::Odometry& m, TwistFrame twist, OdometrySample* out) {
  const auto& pp = m.pose.pose.position;
  if (!std::isfinite(pp.x) || !std::isfinite(pp.y) || !std::isfinite(pp.z)) {
    return fail(MsgError::kNonFinite, "pose.pose.position", "must be finite");
  }
  const auto& o = m.pose.pose.orientation;
  const double n2 = o.w * o.w + o.x * o.x + o.y * o.y + o.z * o.z;
  if (!std::isfinite(n2) || std::fabs(n2 - 1.0) > 1e-3) {
    return fail(MsgError::kBadQuaternion, "pose.pose.orientation", "|q| must be 1 (within 1e-3)");
  }
  if (!finite3(m.twist.twist.linear)) return fail(MsgError::kNonFinite, "twist.twist.linear", "must be finite");
  out->stamp_ns = to_ns(m.header.stamp);
  out->position = Vec3(pp.x, pp.y, pp.z);
  out->attitude = Eigen::Quaterniond(o.w, o.x, o.y, o.z);
  // Renormalise only what is visibly off: a unit quaternion passes bit-exact (bag round trips).
  if (std::fabs(n2 - 1.0) > 1e-12) out->attitude.normalize();
  const Vec3 v(m.twist.twist.linear.x, m.twist.twist.linear.y, m.twist.twist.linear.z);
  out->velocity = twist == TwistFrame::kChild ? Vec3(out->attitude * v) : v;
  return {};
}

void odometry_to_msg(const OdometrySample& s, const std::string& frame_id, const std::string& child_frame_id,
                     nav_msgs::Odometry* m) {
  m->header.stamp = from_ns(s.stamp_ns);
  m->header.frame_id = frame_id;
  m->child_frame_id = child_frame_id;
  m->pose.pose.position.x = s.position.x();
  m->pose.pose.position.y = s.position.y();
  m->pose.pose.position.z = s.position.z();
  m->pose.pose.orientation.w = s.attitude.w();
  m->pose.pose.orientation.x = s.attitude.x();
  m->pose.pose.orientation.y = s.attitude.y();
  m->pose.pose.orientation.z = s.attitude.z();
  const Vec3 vb = s.attitude.conjugate() * s.velocity;  // twist in child_frame_id (message definition)
  m->twist.twist.linear.x = vb.x();
  m->twist.twist.linear.y = vb.y();
  m->twist.twist.linear.z = vb.z();
}

}  // namespace irbl::hal::rosbridge
