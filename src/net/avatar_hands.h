// Remote users' hands (docs/network.md): the hands of a NanoVer avatar (its components hand.left
// and hand.right, poses in the room's metres) as particle hands. Each is the procedural open
// hand with its wrist at the pose and turned with it, carried from the room into the simulation
// through the shared `scene` key (NanoVer's pose of the simulation box in the room). A hand
// slot nobody holds, and a hand the avatar lacks, waits parked below the scene.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/pose.h"
#include "interact/particle_hand.h"
#include "interact/tracking.h"
#include "net/msgpack.h"
#include "net/nanover.h"

namespace tsg {

// NanoVer's `scene`: [px, py, pz, qx, qy, qz, qw, sx, sy, sz], where one nm of the simulation
// lies in the room (a position in metres, a rotation, metres per nm along each axis).
struct ScenePose {
  Vec3d position{};
  Quat rotation{0, 0, 0, 1};
  Vec3d scale{1, 1, 1};
};
// Throws std::invalid_argument naming what is wrong (not 10 finite numbers, a scale that is not
// positive, a rotation that is not a unit quaternion within 1e-3).
ScenePose read_scene_pose(const msgpack::Value& value);
msgpack::Value scene_pose_value(const ScenePose& pose);
// A point of the room (metres) in the simulation (nm), and back.
Vec3d room_to_nm(const ScenePose& pose, Vec3d room);
Vec3d nm_to_room(const ScenePose& pose, Vec3d nm);
// As our browser client places a model it has no pose for: its largest extent 1 m, its centre
// at (0, 1.4, -1) m (about 1 m in front of someone standing at the origin), not turned.
ScenePose fitted_scene_pose(const std::vector<Vec3d>& positions_nm);

// An avatar's hands (components named hand.left and hand.right with a position of 3 and a
// rotation of 4 finite numbers; anything else about it is ignored, a malformed hand is absent).
std::array<std::optional<Pose>, 2> avatar_hands(const msgpack::Value& avatar);

// From the room to a scene's hands' tracking space (the [hands] table's mapping, HandConfig):
// what a particle hand is placed with.
struct RoomToHands {
  ScenePose pose;
  double nm_per_length = 1;  // NanoverUnits
  HandConfig config;
  Vec3d point(Vec3d room) const;
  double length(double metres) const;  // a length in the room (the joints' radii)
};

// The procedural open hand (palm down) with its wrist at `wrist` (the room's metres; -Z of the
// rotation along the fingers, +Y out of the back, as OpenXR's wrist joint), in tracking space.
HandSkeleton hand_in_room(Hand side, const Pose& wrist, const RoomToHands& map);

// One user's hands as a tracking source: each at its avatar's pose (set every tick) or parked.
class AvatarHands final : public TrackingSource {
 public:
  // `parked`: where each hand waits, in tracking space (it also fixes the hand's particles:
  // their number and radius).
  explicit AvatarHands(std::array<HandSkeleton, 2> parked) : parked_(parked), now_(parked) {}
  // A hand that came out of the park or went back since the last sample is placed there at
  // once (it does not sweep through the scene on the way).
  TrackedHand sample(Hand hand, double) override;
  bool present(Hand) const override { return true; }
  double duration_s() const override { return 1e300; }  // as long as the server runs

  // The hand at its avatar's pose, or parked when the avatar has none.
  void set(Hand hand, const std::optional<Pose>& room, const RoomToHands& map);
  void park();

  std::string user;  // the avatar's player id holding these hands; empty: free

 private:
  std::array<HandSkeleton, 2> parked_, now_;
  std::array<bool, 2> is_parked_{true, true}, moved_across_{false, false};
};

}  // namespace tsg
