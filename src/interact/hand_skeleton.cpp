#include "interact/hand_skeleton.h"

#include <cmath>

namespace tsg {
namespace {

constexpr double metres_per_mm = 1e-3;

// The quaternion of the frame with z = -along, y = up (made orthogonal), x = y x z.
std::array<double, 4> orientation(Vec3d along, Vec3d up) {
  const Vec3d z = -normalized(along);
  Vec3d y = normalized(up - z * dot(up, z));
  if (norm(y) < 0.5)
    y = normalized(cross(z, std::abs(z.x) < 0.9 ? Vec3d{1, 0, 0} : Vec3d{0, 1, 0}));
  const Vec3d x = cross(y, z);
  // Rotation matrix columns x, y, z to quaternion.
  const double m00 = x.x, m11 = y.y, m22 = z.z, trace = m00 + m11 + m22;
  std::array<double, 4> q;
  if (trace > 0) {
    const double s = 0.5 / std::sqrt(trace + 1);
    q = {(y.z - z.y) * s, (z.x - x.z) * s, (x.y - y.x) * s, 0.25 / s};
  } else if (m00 > m11 && m00 > m22) {
    const double s = 2 * std::sqrt(1 + m00 - m11 - m22);
    q = {0.25 * s, (y.x + x.y) / s, (z.x + x.z) / s, (y.z - z.y) / s};
  } else if (m11 > m22) {
    const double s = 2 * std::sqrt(1 + m11 - m00 - m22);
    q = {(y.x + x.y) / s, 0.25 * s, (z.y + y.z) / s, (z.x - x.z) / s};
  } else {
    const double s = 2 * std::sqrt(1 + m22 - m00 - m11);
    q = {(z.x + x.z) / s, (z.y + y.z) / s, 0.25 * s, (x.y - y.x) / s};
  }
  return q;
}

}  // namespace

HandSkeleton from_leap(const LeapHand& h) {
  HandSkeleton s{};
  const Vec3d back = -h.palm_normal;  // +Y of OpenXR joints: out of the back of the hand
  auto set = [&](HandJoint j, Vec3d mm, Vec3d along, double width_mm) {
    s[j].position = mm * metres_per_mm;
    s[j].orientation = orientation(along, back);
    s[j].radius = 0.5 * width_mm * metres_per_mm;
  };
  const LeapBone& middle_meta = h.fingers[2][0];
  const Vec3d forward = middle_meta.next_joint - h.wrist_position;
  set(palm, h.palm_position, forward, middle_meta.width);
  set(wrist, h.wrist_position, forward, middle_meta.width);
  // Thumb: Leap proximal, intermediate, distal -> OpenXR metacarpal, proximal, distal, tip.
  const auto& thumb = h.fingers[0];
  const HandJoint thumb_joints[3] = {thumb_metacarpal, thumb_proximal, thumb_distal};
  for (int b = 1; b < 4; ++b)
    set(thumb_joints[b - 1], thumb[b].prev_joint, thumb[b].next_joint - thumb[b].prev_joint,
        thumb[b].width);
  set(thumb_tip, thumb[3].next_joint, thumb[3].next_joint - thumb[3].prev_joint, thumb[3].width);
  // Other fingers: each bone's start is a joint, the distal bone's end the tip.
  for (int f = 1; f < 5; ++f) {
    const auto& bones = h.fingers[std::size_t(f)];
    const std::size_t first = index_metacarpal + std::size_t(f - 1) * 5;
    for (int b = 0; b < 4; ++b)
      set(HandJoint(first + std::size_t(b)), bones[std::size_t(b)].prev_joint,
          bones[std::size_t(b)].next_joint - bones[std::size_t(b)].prev_joint,
          bones[std::size_t(b)].width);
    set(HandJoint(first + 4), bones[3].next_joint, bones[3].next_joint - bones[3].prev_joint,
        bones[3].width);
  }
  return s;
}

}  // namespace tsg
