#include "xr/room.h"

#include <algorithm>
#include <cmath>

namespace tsg {
namespace {

Vec3d centre_of(const std::vector<Vec3d>& points, double* longest = nullptr) {
  if (points.empty()) {
    if (longest) *longest = 1;
    return {};
  }
  Vec3d lo = points[0], hi = points[0];
  for (const Vec3d& q : points) {
    lo = {std::min(lo.x, q.x), std::min(lo.y, q.y), std::min(lo.z, q.z)};
    hi = {std::max(hi.x, q.x), std::max(hi.y, q.y), std::max(hi.z, q.z)};
  }
  if (longest) *longest = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  return (lo + hi) * 0.5;
}

RoomPlacement centred(double metres_per_unit, Vec3d centre, Vec3d at) {
  RoomPlacement p;
  p.metres_per_unit = metres_per_unit;
  p.offset = at - centre * metres_per_unit;
  return p;
}

}  // namespace

Vec3d RoomPlacement::to_room(Vec3d scene) const {
  return offset + rotate(yaw_rotation(yaw), scene * metres_per_unit);
}

Vec3d RoomPlacement::to_scene(Vec3d room) const {
  return rotate(yaw_rotation(-yaw), room - offset) * (1 / metres_per_unit);
}

Quat RoomPlacement::orientation_in_scene(const Quat& room) const {
  return multiply(yaw_rotation(-yaw), room);
}

Mat4 RoomPlacement::matrix() const {
  const double s = metres_per_unit, c = std::cos(yaw) * s, n = std::sin(yaw) * s;
  // Columns: the images of the scene's x, y, z axes, then the offset.
  return {float(c),
          0,
          float(-n),
          0,  //
          0,
          float(s),
          0,
          0,  //
          float(n),
          0,
          float(c),
          0,  //
          float(offset.x),
          float(offset.y),
          float(offset.z),
          1};
}

RoomPlacement hands_placement(const HandConfig& hands, Vec3d at) {
  RoomPlacement p;
  p.metres_per_unit = 1 / hands.scale;
  p.offset = at - hands.origin * p.metres_per_unit;
  return p;
}

RoomPlacement fitted_placement(const std::vector<Vec3d>& points, double length_m, Vec3d at) {
  double longest = 1;
  const Vec3d c = centre_of(points, &longest);
  return centred(length_m / std::max(longest, 1e-9), c, at);
}

RoomPlacement magnified_placement(const std::vector<Vec3d>& points, double magnification,
                                  double length_m, Vec3d at) {
  return centred(magnification * length_m, centre_of(points), at);
}

RoomPlacement recentred(const RoomPlacement& p, Vec3d centre, const Pose& head, double distance_m) {
  // The head's forward direction (-z) flattened onto the floor.
  Vec3d forward = rotate(head.orientation, Vec3d{0, 0, -1});
  forward.y = 0;
  if (norm(forward) < 1e-6) forward = {0, 0, -1};
  forward = normalized(forward);
  RoomPlacement out = p;
  out.yaw = std::atan2(-forward.x, -forward.z);  // the scene's -z points away from the user
  const Vec3d at = head.position + forward * distance_m - Vec3d{0, 0.3, 0};
  out.offset = at - rotate(yaw_rotation(out.yaw), centre * out.metres_per_unit);
  return out;
}

RoomPlacement manipulated(const RoomPlacement& p, const Grips& before, const Grips& now) {
  const bool left = before.left && now.left, right = before.right && now.right;
  RoomPlacement out = p;
  if (left != right) {  // one grip: drag
    const Vec3d d = left ? *now.left - *before.left : *now.right - *before.right;
    out.offset += d;
    return out;
  }
  if (!left) return out;
  const Vec3d m0 = (*before.left + *before.right) * 0.5, m1 = (*now.left + *now.right) * 0.5;
  const Vec3d a = *before.right - *before.left, b = *now.right - *now.left;
  double turn = 0, scale = 1;
  const double ha = std::hypot(a.x, a.z), hb = std::hypot(b.x, b.z);
  if (ha > 0.01 && hb > 0.01) turn = std::atan2(a.z, a.x) - std::atan2(b.z, b.x);
  if (norm(a) > 0.01 && norm(b) > 0.01) scale = std::clamp(norm(b) / norm(a), 0.5, 2.0);
  // Every room point q goes to m1 + R(turn) (scale (q - m0)).
  out.offset = m1 + rotate(yaw_rotation(turn), (p.offset - m0) * scale);
  out.yaw = p.yaw + turn;
  out.metres_per_unit = p.metres_per_unit * scale;
  return out;
}

}  // namespace tsg
