// VR above the OpenXR API: each eye's projection from XrFovf against the frustum's closed form,
// the view from a pose, the scene's placement in the room and its manipulation with the grips,
// XR_EXT_hand_tracking's joints -> HandSkeleton (joints whose valid bits are off included), the
// controllers' bindings and vibration, and the frame budget with made-up timings.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "interact/procedural_hand.h"
#include "xr/controls.h"
#include "xr/frame_budget.h"
#include "xr/hand_tracking.h"
#include "xr/stereo.h"

namespace tsg::test {
namespace {

constexpr double pi = 3.14159265358979323846;

// m (column-major) times (x, y, z, 1), divided by w.
std::array<double, 4> times(const Mat4& m, Vec3d p) {
  std::array<double, 4> out{};
  const double v[4] = {p.x, p.y, p.z, 1};
  for (int row = 0; row < 4; ++row)
    for (int k = 0; k < 4; ++k) out[std::size_t(row)] += double(m[k * 4 + row]) * v[k];
  return out;
}
Vec3d project(const Mat4& m, Vec3d p) {
  const auto c = times(m, p);
  return {c[0] / c[3], c[1] / c[3], c[2] / c[3]};
}

// float matrices: 1e-5 relative is a few float roundings.
constexpr double tol = 1e-5;

TEST(Stereo, AsymmetricFrustumEdgesAndPlanesMapToTheClipCube) {
  const Fov fov{-0.9, 0.6, 0.7, -0.8};  // a typical headset eye: wider towards the nose
  const double n = 0.05, f = 20;
  const Mat4 p = fov_projection(fov, n, f);
  for (double depth : {0.3, 2.0, 15.0}) {
    // Points on the four edges of the frustum at this depth.
    EXPECT_NEAR(project(p, {std::tan(fov.left) * depth, 0, -depth}).x, -1, tol);
    EXPECT_NEAR(project(p, {std::tan(fov.right) * depth, 0, -depth}).x, 1, tol);
    EXPECT_NEAR(project(p, {0, std::tan(fov.up) * depth, -depth}).y, 1, tol);
    EXPECT_NEAR(project(p, {0, std::tan(fov.down) * depth, -depth}).y, -1, tol);
  }
  EXPECT_NEAR(project(p, {0, 0, -n}).z, -1, tol);
  EXPECT_NEAR(project(p, {0, 0, -f}).z, 1, 1e-4);  // far: float rounding of (f + n) / (f - n)
  // A symmetric field of view is the usual perspective: cot(half angle) on the diagonal.
  const Mat4 s = fov_projection({-0.5, 0.5, 0.4, -0.4}, n, f);
  EXPECT_NEAR(s[0], 1 / std::tan(0.5), tol);
  EXPECT_NEAR(s[5], 1 / std::tan(0.4), tol);
  EXPECT_NEAR(s[8], 0, tol);
  EXPECT_NEAR(s[9], 0, tol);
}

TEST(Stereo, EyeViewInvertsThePoseAfterThePlacement) {
  RoomPlacement room;
  room.metres_per_unit = 0.01;
  room.yaw = 0.3;
  room.offset = {0.2, 1.0, -0.5};
  // An eye 1.6 m up, turned 90 degrees to the left (looking along -x).
  const Pose eye{{0.1, 1.6, 0.2}, yaw_rotation(pi / 2)};
  const Mat4 v = eye_view(eye, room);
  for (Vec3d scene : {Vec3d{0, 0, 0}, Vec3d{10, -5, 30}, Vec3d{-40, 2, 7}}) {
    const Vec3d in_room = room.to_room(scene);
    // The eye's frame: -z forward = room -x, x right = room -z, y up.
    const Vec3d d = in_room - eye.position;
    const auto e = times(v, scene);
    EXPECT_NEAR(e[0], -d.z, tol);
    EXPECT_NEAR(e[1], d.y, tol);
    EXPECT_NEAR(e[2], d.x, tol);
  }
  // The renderer reads the placement's scale off the first column (view/renderer.cpp).
  EXPECT_NEAR(std::hypot(v[0], v[1], v[2]), 0.01, 1e-8);
}

TEST(Room, PlacementsMapBothWaysAndTheMatrixAgrees) {
  RoomPlacement p;
  p.metres_per_unit = 0.004;
  p.yaw = -1.1;
  p.offset = {0.3, 0.9, -0.7};
  for (Vec3d q : {Vec3d{1, 2, 3}, Vec3d{-50, 0, 12}}) {
    const Vec3d r = p.to_room(q);
    EXPECT_NEAR(norm(p.to_scene(r) - q), 0, 1e-9);
    const auto m = times(p.matrix(), q);
    EXPECT_NEAR(m[0], r.x, 1e-6);
    EXPECT_NEAR(m[1], r.y, 1e-6);
    EXPECT_NEAR(m[2], r.z, 1e-6);
  }
  // The hands table's mapping: simulation = origin + scale x (room - table point).
  HandConfig hands;
  hands.scale = 100;
  hands.origin = {3, -2, 40};
  const RoomPlacement h = hands_placement(hands);
  const Vec3d room{0.05, 1.2, -0.4};
  EXPECT_NEAR(norm(h.to_scene(room) - (hands.origin + (room - table_point) * 100.0)), 0, 1e-9);
  // Fitted: the longest side 1 m, the centre at the table.
  const RoomPlacement f = fitted_placement({{0, 0, 0}, {0, 2, 250}});
  EXPECT_NEAR(f.metres_per_unit, 1.0 / 250, 1e-12);
  EXPECT_NEAR(norm(f.to_room({0, 1, 125}) - table_point), 0, 1e-12);
  // Magnified: 4e5 times a 24 nm unit.
  EXPECT_NEAR(magnified_placement({{0, 0, 0}}, 4e5, 24e-9).metres_per_unit, 4e5 * 24e-9, 1e-12);
}

TEST(Room, RecentringPutsTheSceneInFrontOfTheHead) {
  const Pose head{{1, 1.7, 2}, yaw_rotation(pi / 2)};  // looking along -x
  const RoomPlacement p = recentred(fitted_placement({{0, 0, 0}, {100, 0, 0}}), {50, 0, 0}, head);
  EXPECT_NEAR(norm(p.to_room({50, 0, 0}) - Vec3d{0.5, 1.4, 2}), 0, 1e-9);
  // The scene's -z now points away from the user, along -x.
  EXPECT_NEAR(
      norm(p.to_room({50, 0, -1}) - p.to_room({50, 0, 0}) - Vec3d{-p.metres_per_unit, 0, 0}), 0,
      1e-9);
}

TEST(Room, GripsDragTurnAndScaleWithTheSceneUnderThem) {
  RoomPlacement p;
  p.metres_per_unit = 0.01;
  p.offset = {0, 1, -0.5};
  // One grip: the scene moves with it.
  const RoomPlacement dragged = manipulated(p, {{}, Vec3d{0, 1, 0}}, {{}, Vec3d{0.1, 1.2, 0}});
  EXPECT_NEAR(norm(dragged.offset - Vec3d{0.1, 1.2, -0.5}), 0, 1e-12);
  EXPECT_EQ(dragged.metres_per_unit, p.metres_per_unit);
  // Both grips: the scene points under each grip stay under it through a move, a quarter turn
  // about the vertical and a doubling of the grips' distance.
  const Grips before{Vec3d{-0.2, 1, -0.4}, Vec3d{0.2, 1, -0.4}};
  const Grips after{Vec3d{0.3, 1.1, -0.8}, Vec3d{0.3, 1.1, 0.0}};  // turned 90 deg, 0.8 m apart
  const Vec3d under_left = p.to_scene(*before.left), under_right = p.to_scene(*before.right);
  const RoomPlacement q = manipulated(p, before, after);
  EXPECT_NEAR(norm(q.to_room(under_left) - *after.left), 0, 1e-9);
  EXPECT_NEAR(norm(q.to_room(under_right) - *after.right), 0, 1e-9);
  EXPECT_NEAR(q.metres_per_unit, 0.02, 1e-12);
  // Grips let go: nothing moves.
  const RoomPlacement still = manipulated(p, before, {});
  EXPECT_EQ(still.offset.x, p.offset.x);
}

// Joint locations from a skeleton in the room, every bit valid.
void locate(const HandSkeleton& s, XrHandJointLocationEXT (&out)[XR_HAND_JOINT_COUNT_EXT]) {
  for (std::size_t j = 0; j < hand_joint_count; ++j) {
    out[j].locationFlags = XR_SPACE_LOCATION_POSITION_VALID_BIT |
                           XR_SPACE_LOCATION_ORIENTATION_VALID_BIT |
                           XR_SPACE_LOCATION_POSITION_TRACKED_BIT |
                           XR_SPACE_LOCATION_ORIENTATION_TRACKED_BIT;
    out[j].pose.position = {float(s[j].position.x), float(s[j].position.y), float(s[j].position.z)};
    out[j].pose.orientation = {float(s[j].orientation[0]), float(s[j].orientation[1]),
                               float(s[j].orientation[2]), float(s[j].orientation[3])};
    out[j].radius = float(s[j].radius);
  }
}

TEST(HandTracking, JointsBecomeTheSkeletonInTheHandsTrackingSpace) {
  RoomPlacement start;
  start.metres_per_unit = 0.01;
  start.offset = {0, 1, -0.5};
  RoomPlacement now = start;  // the user has since turned and doubled the scene
  now.yaw = 0.5;
  now.metres_per_unit = 0.02;
  const HandSkeleton room = procedural_hand(Hand::right, {0.1, 1.1, -0.4}, 0.3);
  XrHandJointLocationEXT joints[XR_HAND_JOINT_COUNT_EXT]{};
  locate(room, joints);
  const TrackedHand t = to_tracked_hand(joints, true, now, 0.01, HandSkeleton{});
  ASSERT_TRUE(t.tracked);
  for (std::size_t j = 0; j < hand_joint_count; ++j) {
    // HandConfig scale 1 / 0.01 turns tracking metres into the scene point under the joint.
    EXPECT_NEAR(norm(t.skeleton[j].position * 100.0 - now.to_scene(room[j].position)), 0, 1e-4);
    EXPECT_NEAR(t.skeleton[j].radius, room[j].radius * 0.5, 1e-7);  // the scene is twice as big
  }
  // Turned into the scene's axes: the scene's yaw is undone.
  const Vec3d bone_room = rotate(room[index_distal].orientation, {0, 0, -1});
  const Vec3d bone = rotate(t.skeleton[index_distal].orientation, {0, 0, -1});
  EXPECT_NEAR(norm(bone - rotate(yaw_rotation(-0.5), bone_room)), 0, 1e-6);
}

TEST(HandTracking, InvalidJointsBorrowFromTheirAncestorsAndALostHandFreezes) {
  RoomPlacement p;  // identity, 1 m per unit
  const HandSkeleton last = procedural_hand(Hand::left, {0, 0, 0});
  const HandSkeleton now = procedural_hand(Hand::left, {0.2, 0.1, 0});  // moved by (0.2, 0.1, 0)
  XrHandJointLocationEXT joints[XR_HAND_JOINT_COUNT_EXT]{};
  locate(now, joints);
  joints[index_tip].locationFlags = 0;  // position and orientation lost
  joints[index_distal].locationFlags &= ~XrSpaceLocationFlags(
      XR_SPACE_LOCATION_ORIENTATION_VALID_BIT);
  TrackedHand t = to_tracked_hand(joints, true, p, 1, last);
  ASSERT_TRUE(t.tracked);
  // The tip keeps its offset from its nearest valid ancestor (the distal joint) of last time.
  EXPECT_NEAR(
      norm(t.skeleton[index_tip].position -
           (now[index_distal].position + last[index_tip].position - last[index_distal].position)),
      0, 1e-6);
  EXPECT_EQ(t.skeleton[index_tip].radius, last[index_tip].radius);
  // Orientations from the nearest ancestor with a valid one (the intermediate joint).
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(t.skeleton[index_distal].orientation[k], now[index_intermediate].orientation[k],
                1e-6);
    EXPECT_NEAR(t.skeleton[index_tip].orientation[k], now[index_intermediate].orientation[k], 1e-6);
  }
  // A joint never seen sits on its ancestor.
  t = to_tracked_hand(joints, true, p, 1, HandSkeleton{});
  EXPECT_NEAR(norm(t.skeleton[index_tip].position - now[index_distal].position), 0, 1e-6);
  EXPECT_NEAR(t.skeleton[index_tip].radius, now[index_distal].radius, 1e-7);
  // No palm, no wrist, or an inactive tracker: the hand is lost and stays where it was.
  for (HandJoint missing : {palm, wrist}) {
    locate(now, joints);
    joints[missing].locationFlags = 0;
    t = to_tracked_hand(joints, true, p, 1, last);
    EXPECT_FALSE(t.tracked);
    EXPECT_EQ(t.skeleton[wrist].position.x, last[wrist].position.x);
  }
  locate(now, joints);
  EXPECT_FALSE(to_tracked_hand(joints, false, p, 1, last).tracked);
}

TEST(HandTracking, EveryJointsAncestorsLeadToTheWrist) {
  for (std::size_t j = 2; j < hand_joint_count; ++j) {
    HandJoint k = HandJoint(j);
    int steps = 0;
    while (k != wrist && steps < 5) k = parent_joint(k), ++steps;
    EXPECT_EQ(k, wrist) << "joint " << j;
  }
  EXPECT_EQ(parent_joint(palm), wrist);
  EXPECT_EQ(parent_joint(thumb_tip), thumb_distal);
  EXPECT_EQ(parent_joint(ring_metacarpal), wrist);
}

TEST(Controls, EveryProfileBindsAimGripGrabAndVibrationOnBothHands) {
  const auto& profiles = suggested_bindings();
  std::set<std::string> names;
  for (const VrProfileBindings& p : profiles) {
    names.insert(p.profile);
    for (const char* hand : {"/user/hand/left/", "/user/hand/right/"})
      for (VrControl c : {VrControl::aim, VrControl::grip, VrControl::grab, VrControl::vibrate}) {
        bool found = false;
        for (const VrBinding& b : p.bindings) found |= b.control == c && b.path.rfind(hand, 0) == 0;
        EXPECT_TRUE(found) << p.profile << " " << hand << info(c).name;
      }
    std::set<std::string> paths;
    for (const VrBinding& b : p.bindings) {
      EXPECT_TRUE(b.path.find("/input/") != std::string::npos ||
                  b.path.find("/output/haptic") != std::string::npos)
          << b.path;
      EXPECT_TRUE(paths.insert(b.path + info(b.control).name).second) << "twice: " << b.path;
      // Poses bind to poses, vibration to the haptic output.
      const bool pose = b.path.size() > 5 && b.path.substr(b.path.size() - 5) == "/pose";
      EXPECT_EQ(pose, info(b.control).kind == VrControlKind::pose) << b.path;
      EXPECT_EQ(b.path.find("/output/haptic") != std::string::npos,
                info(b.control).kind == VrControlKind::vibration)
          << b.path;
    }
  }
  EXPECT_EQ(names, (std::set<std::string>{"/interaction_profiles/khr/simple_controller",
                                          "/interaction_profiles/oculus/touch_controller",
                                          "/interaction_profiles/valve/index_controller",
                                          "/interaction_profiles/htc/vive_controller"}));
}

TEST(Controls, TheStrongestSiteVibratesTheController) {
  std::array<HapticSiteFrame, haptic_site_count> sites{};
  EXPECT_EQ(vibration(sites).amplitude, 0);
  EXPECT_EQ(vibration(sites).frequency_hz, 0);
  sites[index_site].command = {0x11, 128, 64, 192};  // frequency, amplitude, pressure
  sites[thumb_site].command = {0x10, 255, 0, 64};
  const Vibration v = vibration(sites);
  EXPECT_FLOAT_EQ(v.amplitude, 192.0f / 255.0f);
  EXPECT_FLOAT_EQ(v.frequency_hz, 60.0f + 260.0f * 128.0f / 255.0f);
  sites[index_site].command.frequency = 0;  // touching without sliding: the runtime's default
  EXPECT_EQ(vibration(sites).frequency_hz, 0);
}

TEST(FrameBudget, CyclesFillWhatRenderingLeavesOfThePeriod) {
  CycleBudget b(1 / 90.0);
  EXPECT_EQ(b.cycles(), 1u);  // nothing measured yet
  b.batch_done(100, 0.01);    // 100 cycles in 10 ms
  b.rendered(0.003);
  // 0.8 x 11.11 ms - 3 ms = 5.89 ms free: 100 x 5.89 / 10 = 58.9 cycles.
  EXPECT_EQ(b.cycles(), 58u);
  // A batch that fitted well grows the next, at most to twice and one.
  b.batch_done(10, 0.0001);
  EXPECT_EQ(b.cycles(), 21u);
  // A fixed cost per batch (2 ms) and 0.1 ms a cycle: the scaling settles where the batch fits.
  std::uint64_t n = 1;
  for (int i = 0; i < 30; ++i) {
    b.batch_done(n, 0.002 + 1e-4 * double(n));
    n = b.cycles();
  }
  EXPECT_NEAR(double(n), (0.8 / 90 - 0.003 - 0.002) / 1e-4, 1.0);  // 38.9
  // Rendering alone over the period: the simulation keeps a quarter of it, 2.78 ms.
  for (int i = 0; i < 40; ++i) b.rendered(0.02);
  for (int i = 0; i < 30; ++i) {
    b.batch_done(n, 0.002 + 1e-4 * double(n));
    n = b.cycles();
  }
  EXPECT_NEAR(double(n), (0.25 / 90 - 0.002) / 1e-4, 1.0);  // 7.8
  // Cycles slower than the whole period: one per batch, the simulation never stops.
  for (int i = 0; i < 10; ++i) b.batch_done(b.cycles(), 1.0 * double(b.cycles()));
  EXPECT_EQ(b.cycles(), 1u);
  b.set_period(1 / 60.0);  // the runtime changed its rate
  EXPECT_THROW(b.set_period(0), ParameterError);
  EXPECT_THROW(CycleBudget(1 / 90.0, 0), ParameterError);
  EXPECT_THROW(CycleBudget(1 / 90.0, 0.5, 0.6), ParameterError);
}

}  // namespace
}  // namespace tsg::test
