#include "trajectory_csv.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>

namespace irbl::app {

bool Trajectory::load(const std::string& path, std::string* error) {
  std::ifstream in(path);
  if (!in) {
    if (error) *error = "cannot open trajectory " + path;
    return false;
  }
  s_.clear();
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos) continue;
    const char c = line[first];
    if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '+' || c == '.')) continue;
    double v[8];
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &v[6],
                    &v[7]) != 8) {
      if (error) *error = path + ":" + std::to_string(lineno) + ": expected t,x,y,z,qw,qx,qy,qz";
      return false;
    }
    TrajectorySample s;
    s.t = v[0];
    s.p = {v[1], v[2], v[3]};
    s.q = Eigen::Quaterniond(v[4], v[5], v[6], v[7]);
    const double n = s.q.norm();
    bool finite = true;
    for (double x : v) finite = finite && std::isfinite(x);
    if (!finite || n < 1e-9 || (!s_.empty() && !(s.t > s_.back().t))) {
      if (error) *error = path + ":" + std::to_string(lineno) + ": non-finite value, zero quaternion or time not increasing";
      return false;
    }
    s.q.coeffs() /= n;
    s_.push_back(s);
  }
  if (s_.empty()) {
    if (error) *error = path + ": no samples";
    return false;
  }
  return true;
}

TrajectorySample Trajectory::at(double t) const {
  if (t <= s_.front().t) return s_.front();
  if (t >= s_.back().t) return s_.back();
  const auto it = std::upper_bound(s_.begin(), s_.end(), t, [](double x, const TrajectorySample& s) { return x < s.t; });
  const TrajectorySample& b = *it;
  const TrajectorySample& a = *(it - 1);
  const double u = (t - a.t) / (b.t - a.t);
  TrajectorySample r;
  r.t = t;
  r.p = a.p + u * (b.p - a.p);
  r.q = a.q.slerp(u, b.q).normalized();
  return r;
}

}  // namespace irbl::app
