// Leap Motion's bones onto the 26 OpenXR joints, on a known pose: a flat right hand, fingers
// along -z (Leap's forward), palm facing down (-y).
#include <gtest/gtest.h>

#include <cmath>

#include "interact/hand_skeleton.h"

namespace tsg::test {
namespace {

// Finger f at x = 20 (f - 2) mm, bones 40, 25, 20, 15 mm long from z = -60 (mm), width 16 - f.
LeapHand flat_hand() {
  LeapHand h;
  h.palm_position = {0, 0, -30};
  h.palm_normal = {0, -1, 0};
  h.wrist_position = {0, 0, 0};
  const double lengths[4] = {40, 25, 20, 15};
  for (int f = 0; f < 5; ++f) {
    double z = f == 0 ? -20 : -10;
    const double x = 20.0 * (f - 2);
    for (int b = 0; b < 4; ++b) {
      const double len = (f == 0 && b == 0) ? 0 : lengths[b];  // Leap: empty thumb metacarpal
      LeapBone& bone = h.fingers[std::size_t(f)][std::size_t(b)];
      bone.prev_joint = {x, 0, z};
      z -= len;
      bone.next_joint = {x, 0, z};
      bone.width = 16.0 - f;
    }
  }
  return h;
}

// Rotates v by the unit quaternion q (x, y, z, w).
Vec3d rotate(const std::array<double, 4>& q, Vec3d v) {
  const Vec3d u{q[0], q[1], q[2]};
  const double w = q[3];
  return u * (2 * dot(u, v)) + v * (w * w - dot(u, u)) + cross(u, v) * (2 * w);
}

TEST(HandSkeleton, LeapBonesMapOntoTheOpenXRJoints) {
  const LeapHand h = flat_hand();
  const HandSkeleton s = from_leap(h);
  EXPECT_LT(norm(s[palm].position - Vec3d{0, 0, -0.030}), 1e-12);
  EXPECT_LT(norm(s[wrist].position), 1e-12);
  // Index: metacarpal starts at z = -10 mm, the tip is 100 mm further.
  EXPECT_LT(norm(s[index_metacarpal].position - Vec3d{-0.020, 0, -0.010}), 1e-12);
  EXPECT_LT(norm(s[index_proximal].position - Vec3d{-0.020, 0, -0.050}), 1e-12);
  EXPECT_LT(norm(s[index_intermediate].position - Vec3d{-0.020, 0, -0.075}), 1e-12);
  EXPECT_LT(norm(s[index_distal].position - Vec3d{-0.020, 0, -0.095}), 1e-12);
  EXPECT_LT(norm(s[index_tip].position - Vec3d{-0.020, 0, -0.110}), 1e-12);
  EXPECT_LT(norm(s[little_tip].position - Vec3d{0.040, 0, -0.110}), 1e-12);
  // Thumb: Leap's proximal bone is OpenXR's metacarpal (its own metacarpal is empty).
  EXPECT_LT(norm(s[thumb_metacarpal].position - h.fingers[0][1].prev_joint * 1e-3), 1e-12);
  EXPECT_LT(norm(s[thumb_tip].position - h.fingers[0][3].next_joint * 1e-3), 1e-12);
  // Radii: half the bone's width, in metres.
  EXPECT_DOUBLE_EQ(s[index_proximal].radius, 0.5 * 15e-3);
  EXPECT_DOUBLE_EQ(s[thumb_tip].radius, 0.5 * 16e-3);
  // Orientation: -Z along the bone towards the tip, +Y out of the back of the hand (+y here).
  for (std::size_t j = thumb_metacarpal; j < hand_joint_count; ++j) {
    const auto& q = s[j].orientation;
    EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0, 1e-12);
    EXPECT_LT(norm(rotate(q, {0, 0, -1}) - Vec3d{0, 0, -1}), 1e-9) << j;
    EXPECT_LT(norm(rotate(q, {0, 1, 0}) - Vec3d{0, 1, 0}), 1e-9) << j;
  }
}

TEST(HandSkeleton, OrientationFollowsABentFinger) {
  LeapHand h = flat_hand();
  // Bend the index distal bone straight down (-y).
  LeapBone& d = h.fingers[1][3];
  d.next_joint = d.prev_joint + Vec3d{0, -15, 0};
  const HandSkeleton s = from_leap(h);
  EXPECT_LT(norm(rotate(s[index_distal].orientation, {0, 0, -1}) - Vec3d{0, -1, 0}), 1e-9);
}

TEST(HandSkeleton, OrientationOfAHandTurnedOver) {
  // Fingers along +z and the palm facing up: a half turn about x from the flat hand.
  LeapHand h = flat_hand();
  h.palm_normal = {0, 1, 0};
  for (auto& finger : h.fingers)
    for (LeapBone& b : finger) {
      b.prev_joint.z = -b.prev_joint.z;
      b.next_joint.z = -b.next_joint.z;
    }
  const HandSkeleton s = from_leap(h);
  for (std::size_t j = index_metacarpal; j < hand_joint_count; ++j) {
    EXPECT_LT(norm(rotate(s[j].orientation, {0, 0, -1}) - Vec3d{0, 0, 1}), 1e-9) << j;
    EXPECT_LT(norm(rotate(s[j].orientation, {0, 1, 0}) - Vec3d{0, -1, 0}), 1e-9) << j;
  }
}

}  // namespace
}  // namespace tsg::test
