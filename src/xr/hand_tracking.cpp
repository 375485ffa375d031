#include "xr/hand_tracking.h"

#include <optional>

namespace tsg {

static_assert(std::size_t(XR_HAND_JOINT_COUNT_EXT) == std::size_t(hand_joint_count));
static_assert(std::size_t(XR_HAND_JOINT_LITTLE_TIP_EXT) == std::size_t(little_tip));
static_assert(std::size_t(XR_HAND_JOINT_THUMB_METACARPAL_EXT) == std::size_t(thumb_metacarpal));

HandJoint parent_joint(HandJoint j) {
  switch (j) {
    case palm: return wrist;
    case wrist: return palm;
    case thumb_metacarpal:
    case index_metacarpal:
    case middle_metacarpal:
    case ring_metacarpal:
    case little_metacarpal: return wrist;
    default: return HandJoint(j - 1);
  }
}

TrackedHand to_tracked_hand(const XrHandJointLocationEXT (&joints)[XR_HAND_JOINT_COUNT_EXT],
                            bool active, const RoomPlacement& now, double start_metres_per_unit,
                            const HandSkeleton& last) {
  const auto valid = [&](std::size_t j, XrSpaceLocationFlags bit) {
    return (joints[j].locationFlags & bit) != 0;
  };
  constexpr XrSpaceLocationFlags position = XR_SPACE_LOCATION_POSITION_VALID_BIT;
  constexpr XrSpaceLocationFlags orientation = XR_SPACE_LOCATION_ORIENTATION_VALID_BIT;
  if (!active || !valid(palm, position) || !valid(wrist, position)) return {last, false};
  // Room metres -> tracking metres of the hands (see the header).
  const double k = start_metres_per_unit, r = start_metres_per_unit / now.metres_per_unit;
  TrackedHand out{last, true};
  HandSkeleton& s = out.skeleton;
  for (std::size_t j = 0; j < hand_joint_count; ++j) {
    if (!valid(j, position)) continue;
    const XrPosef& p = joints[j].pose;
    s[j].position = now.to_scene(Vec3d{p.position.x, p.position.y, p.position.z}) * k;
    s[j].radius = joints[j].radius * r;
    if (valid(j, orientation))
      s[j].orientation = now.orientation_in_scene(
          Quat{p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w});
  }
  // The nearest ancestor valid in `bit`, or none (palm and wrist both invalid in it; their
  // positions are valid here).
  const auto ancestor = [&](HandJoint j, XrSpaceLocationFlags bit) -> std::optional<HandJoint> {
    for (std::size_t step = 0; step < hand_joint_count; ++step)
      if (valid(j = parent_joint(j), bit)) return j;
    return std::nullopt;
  };
  for (std::size_t j = 0; j < hand_joint_count; ++j) {
    const auto joint = HandJoint(j);
    if (!valid(j, position)) {
      const HandJoint a = *ancestor(joint, position);
      s[j].position = s[a].position + (last[j].position - last[a].position);
      if (last[j].radius <= 0) s[j].radius = s[a].radius;
    }
    if (valid(j, orientation)) continue;
    if (const auto a = ancestor(joint, orientation)) s[j].orientation = s[*a].orientation;
  }
  return out;
}

}  // namespace tsg
