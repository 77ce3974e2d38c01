#pragma once
// Fixed-size Eigen types used across the core. Dynamic-size Eigen types are not used in core/.
#include <Eigen/Core>

namespace irbl {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Mat3 = Eigen::Matrix3d;

}  // namespace irbl
