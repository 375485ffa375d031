// Hand skeletons in the OpenXR hand-tracking convention (XR_EXT_hand_tracking): 26 joints per
// hand with a pose and a radius, in metres; and the mapping from Leap Motion's bone model
// (metacarpal, proximal, intermediate, distal per finger, millimetres) onto it.
#pragma once

#include <array>
#include <cstddef>

#include "core/vec3.h"

namespace tsg {

// XrHandJointEXT order.
enum HandJoint : std::size_t {
  palm,
  wrist,
  thumb_metacarpal,
  thumb_proximal,
  thumb_distal,
  thumb_tip,
  index_metacarpal,
  index_proximal,
  index_intermediate,
  index_distal,
  index_tip,
  middle_metacarpal,
  middle_proximal,
  middle_intermediate,
  middle_distal,
  middle_tip,
  ring_metacarpal,
  ring_proximal,
  ring_intermediate,
  ring_distal,
  ring_tip,
  little_metacarpal,
  little_proximal,
  little_intermediate,
  little_distal,
  little_tip,
  hand_joint_count
};

struct JointPose {
  Vec3d position;                                 // metres
  std::array<double, 4> orientation{0, 0, 0, 1};  // quaternion x, y, z, w: -Z along the bone
                                                  // towards the tip, +Y out of the back of the hand
  double radius = 0;                              // metres
};

using HandSkeleton = std::array<JointPose, hand_joint_count>;

// Leap Motion's model of one hand, millimetres. Fingers: thumb, index, middle, ring, pinky;
// bones: metacarpal, proximal, intermediate, distal (the thumb's metacarpal has zero length).
struct LeapBone {
  Vec3d prev_joint, next_joint;
  double width = 0;
};
struct LeapHand {
  Vec3d palm_position, palm_normal{0, -1, 0}, wrist_position;
  std::array<std::array<LeapBone, 4>, 5> fingers{};
};

// Positions of every joint; radii are half the width of the bone that starts at the joint (the
// tip: of the distal bone; palm and wrist: of the middle metacarpal). The thumb's OpenXR
// metacarpal is Leap's proximal bone (Leap models the thumb with an empty metacarpal).
HandSkeleton from_leap(const LeapHand& hand);

}  // namespace tsg
