// Rigid poses as OpenXR gives them (a position and a unit quaternion x, y, z, w), with the few
// quaternion operations the headset's views, hands and controllers need.
#pragma once

#include <array>
#include <cmath>

#include "core/vec3.h"

namespace tsg {

using Quat = std::array<double, 4>;  // x, y, z, w

struct Pose {
  Vec3d position{};
  Quat orientation{0, 0, 0, 1};
};

inline Quat multiply(const Quat& a, const Quat& b) {
  return {a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1],
          a[3] * b[1] - a[0] * b[2] + a[1] * b[3] + a[2] * b[0],
          a[3] * b[2] + a[0] * b[1] - a[1] * b[0] + a[2] * b[3],
          a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2]};
}
inline Quat conjugate(const Quat& q) { return {-q[0], -q[1], -q[2], q[3]}; }
inline double squared_norm(const Quat& q) {
  return q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
}
inline Quat normalised(const Quat& q) {
  const double n = std::sqrt(squared_norm(q));
  return {q[0] / n, q[1] / n, q[2] / n, q[3] / n};
}
// The rotation by `angle` radians about the room's vertical (+y).
inline Quat yaw_rotation(double angle) { return {0, std::sin(angle / 2), 0, std::cos(angle / 2)}; }
// v rotated by the unit quaternion q.
inline Vec3d rotate(const Quat& q, Vec3d v) {
  const Vec3d u{q[0], q[1], q[2]};
  const Vec3d t = cross(u, v) * 2.0;
  return v + t * q[3] + cross(u, t);
}

}  // namespace tsg
