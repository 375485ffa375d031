// Rigid transforms for the OpenXR test runtime: a pose maps its space's coordinates into the
// parent's (OpenXR's XrPosef), so compose(a, b) is b seen from a's parent.
#pragma once

#include <openxr/openxr.h>

#include <cmath>

namespace tsg::xr_runtime {

inline constexpr XrPosef identity_pose{{0.0f, 0.0f, 0.0f, 1.0f}, {0.0f, 0.0f, 0.0f}};

inline XrQuaternionf multiply(const XrQuaternionf& a, const XrQuaternionf& b) {
  return {
      a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y, a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
      a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w, a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z};
}

inline XrQuaternionf conjugate(const XrQuaternionf& q) { return {-q.x, -q.y, -q.z, q.w}; }

// v rotated by the unit quaternion q: q v q*.
inline XrVector3f rotate(const XrQuaternionf& q, const XrVector3f& v) {
  XrQuaternionf r = multiply(multiply(q, {v.x, v.y, v.z, 0.0f}), conjugate(q));
  return {r.x, r.y, r.z};
}

inline XrPosef compose(const XrPosef& a, const XrPosef& b) {
  XrVector3f p = rotate(a.orientation, b.position);
  return {multiply(a.orientation, b.orientation),
          {a.position.x + p.x, a.position.y + p.y, a.position.z + p.z}};
}

inline XrPosef inverse(const XrPosef& a) {
  XrQuaternionf q = conjugate(a.orientation);
  XrVector3f p = rotate(q, a.position);
  return {q, {-p.x, -p.y, -p.z}};
}

// OpenXR asks a pose's orientation to be of unit length, within a runtime-chosen tolerance.
inline bool valid_pose(const XrPosef& p) {
  const XrQuaternionf& q = p.orientation;
  return std::abs(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w - 1.0f) < 1e-2f;
}

}  // namespace tsg::xr_runtime
