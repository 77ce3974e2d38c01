#pragma once
// Trajectory file: CSV rows t,x,y,z,qw,qx,qy,qz (seconds, metres, unit quaternion body->world);
// lines that do not start with a number (headers, comments) are skipped. Sampled by linear
// interpolation of position and slerp of attitude; clamped at both ends.
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace irbl::app {

struct TrajectorySample {
  double t = 0;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
};

class Trajectory {
 public:
  bool load(const std::string& path, std::string* error);
  [[nodiscard]] bool empty() const { return s_.empty(); }
  [[nodiscard]] double t_begin() const { return s_.front().t; }
  [[nodiscard]] double t_end() const { return s_.back().t; }
  [[nodiscard]] TrajectorySample at(double t) const;
  [[nodiscard]] const std::vector<TrajectorySample>& samples() const { return s_; }

 private:
  std::vector<TrajectorySample> s_;
};

}  // namespace irbl::app
