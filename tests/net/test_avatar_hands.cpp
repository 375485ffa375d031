// Remote users' hands: NanoVer's `scene` pose read and refused, room and simulation points
// mapped both ways, the pose our browser client fits, an avatar's hands parsed (a malformed hand
// is absent), the procedural hand put at a wrist pose and turned with it, and a hand that leaves
// or enters the park placed at once.
#include <gtest/gtest.h>

#include <cmath>

#include "interact/procedural_hand.h"
#include "net/avatar_hands.h"

namespace tsg::test {
namespace {

using msgpack::Array;
using msgpack::Map;
using msgpack::Value;

void expect_near(Vec3d a, Vec3d b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

TEST(ScenePose, ReadWrittenAndRefused) {
  const double h = std::sqrt(0.5);
  const ScenePose p = read_scene_pose(Array{1.0, 2.0, 3.0, 0.0, h, 0.0, h, 0.5, 0.5, 0.5});
  EXPECT_EQ(p.position.x, 1.0);
  EXPECT_NEAR(p.rotation[1], h, 1e-15);
  EXPECT_EQ(p.scale.z, 0.5);
  EXPECT_EQ(scene_pose_value(p), Value(Array{1.0, 2.0, 3.0, p.rotation[0], p.rotation[1],
                                             p.rotation[2], p.rotation[3], 0.5, 0.5, 0.5}));
  const auto refused = [](const Value& v, const std::string& why) {
    try {
      read_scene_pose(v);
      ADD_FAILURE() << "accepted " << why;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  };
  refused(Array{1.0, 2.0}, "not 10 finite numbers");
  refused(Value(Map{}), "not 10 finite numbers");
  refused(Array{0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, std::nan("")}, "not 10 finite");
  refused(Array{0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 2.0, 1.0, 1.0, 1.0}, "unit quaternion");
  refused(Array{0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 1.0}, "not positive");
}

TEST(ScenePose, MapsTheRoomToNanometresAndBack) {
  const double h = std::sqrt(0.5);
  // Turned a quarter about y (+x of the simulation along -z of the room), 1 mm per nm.
  const ScenePose p{{0.5, 1.0, -2.0}, {0, h, 0, h}, {1e-3, 1e-3, 1e-3}};
  expect_near(nm_to_room(p, {100, 0, 0}), {0.5, 1.0, -2.1}, 1e-12);
  expect_near(room_to_nm(p, {0.5, 1.0, -2.1}), {100, 0, 0}, 1e-9);
  const Vec3d x{12.5, -40, 7};
  expect_near(room_to_nm(p, nm_to_room(p, x)), x, 1e-9);
}

TEST(ScenePose, FittedAsTheBrowserClientFitsAModel) {
  // 2 um along x: 1 m in the room, centred 1 m in front at 1.4 m.
  const ScenePose p = fitted_scene_pose({{0, 0, 0}, {2000, 100, 50}});
  EXPECT_DOUBLE_EQ(p.scale.x, 1.0 / 2000);
  expect_near(nm_to_room(p, {1000, 50, 25}), {0, 1.4, -1.0}, 1e-12);
  expect_near(nm_to_room(p, {2000, 50, 25}), {0.5, 1.4, -1.0}, 1e-12);
}

Value component(const std::string& name, Array position, Array rotation) {
  return Map{{"name", name}, {"position", position}, {"rotation", rotation}};
}

TEST(AvatarHands, AnAvatarsHandsAreReadAndAMalformedOneIsAbsent) {
  const Value avatar = Map{
      {"playerid", "bob"},
      {"components",
       Array{component("headset", {0.0, 1.6, 0.0}, {0.0, 0.0, 0.0, 1.0}),
             component("hand.left", {0.1, 1.0, -0.3}, {0.0, 0.0, 0.0, 1.02}),  // normalised
             component("hand.right", {0.2, "high", -0.3}, {0.0, 0.0, 0.0, 1.0})}}};
  const auto hands = avatar_hands(avatar);
  ASSERT_TRUE(hands[0]);
  expect_near(hands[0]->position, {0.1, 1.0, -0.3}, 0);
  EXPECT_EQ(hands[0]->orientation[3], 1.0);
  EXPECT_FALSE(hands[1]) << "a position that is not 3 numbers";
  EXPECT_FALSE(avatar_hands(Value("not a map"))[0]);
  EXPECT_FALSE(avatar_hands(Map{{"components", Array{1, 2}}})[1]);
  const Value zero = Map{
      {"components", Array{component("hand.right", {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0, 0.0})}}};
  EXPECT_FALSE(avatar_hands(zero)[1]) << "no rotation";
}

TEST(AvatarHands, TheHandFollowsTheWristPoseIntoTrackingSpace) {
  RoomToHands map;
  map.pose = {{0, 1, 0}, {0, 0, 0, 1}, {1e-3, 1e-3, 1e-3}};  // 1 mm per nm, not turned
  map.nm_per_length = 24;                                    // one diameter is 24 nm
  map.config.scale = 100;                                    // the [hands] table's default
  map.config.origin = {1, 2, 3};
  // OpenXR's wrist with the fingers along -z, turned a quarter about y: the fingers along -x.
  const double h = std::sqrt(0.5);
  const Pose wrist{{0.24, 1.0, 0}, {0, h, 0, h}};
  const HandSkeleton s = hand_in_room(Hand::right, wrist, map);
  // The wrist: 0.24 m from the scene's origin is 240 nm, 10 diameters, tracking (10 - 1) / 100.
  const HandSkeleton local = procedural_hand(Hand::right, {0, 0, 0});
  expect_near(s[HandJoint::wrist].position, {(10 - 1) / 100.0, -0.02, -0.03}, 1e-12);
  // Every joint as far from the wrist as in the hand itself, scaled by 1e3 / 24 / 100.
  const double k = 1e3 / 24 / 100;
  for (std::size_t j = 0; j < hand_joint_count; ++j) {
    EXPECT_NEAR(norm(s[j].position - s[HandJoint::wrist].position),
                k * norm(local[j].position - local[HandJoint::wrist].position), 1e-12);
    EXPECT_NEAR(s[j].radius, k * local[j].radius, 1e-15);
  }
  // The procedural hand's fingers point along +x: here along -x.
  EXPECT_LT(s[HandJoint::index_tip].position.x, s[HandJoint::wrist].position.x - 0.1 * k);
  EXPECT_NEAR(s[HandJoint::middle_tip].position.z - s[HandJoint::wrist].position.z, 0, 0.03 * k);
}

TEST(AvatarHands, LeavingOrEnteringTheParkPlacesTheHandAtOnce) {
  const HandSkeleton parked = procedural_hand(Hand::left, {0, -5, 0});
  AvatarHands hands({parked, procedural_hand(Hand::right, {0, -5, 0})});
  RoomToHands map;
  EXPECT_FALSE(hands.sample(Hand::left, 0).placed) << "it starts where it waits";
  hands.set(Hand::left, Pose{{0, 1, 0}, {0, 0, 0, 1}}, map);
  EXPECT_TRUE(hands.sample(Hand::left, 0).placed) << "out of the park";
  hands.set(Hand::left, Pose{{0, 1.1, 0}, {0, 0, 0, 1}}, map);
  TrackedHand t = hands.sample(Hand::left, 0);
  EXPECT_FALSE(t.placed) << "moving with the avatar";
  EXPECT_TRUE(t.tracked);
  hands.set(Hand::left, Pose{{0, 1.2, 0}, {0, 0, 0, 1}}, map);
  hands.park();  // before the next sample: still placed, now in the park
  t = hands.sample(Hand::left, 0);
  EXPECT_TRUE(t.placed);
  expect_near(t.skeleton[HandJoint::wrist].position, parked[HandJoint::wrist].position, 0);
  EXPECT_FALSE(hands.sample(Hand::right, 0).placed) << "the right hand never left";
}

}  // namespace
}  // namespace tsg::test
