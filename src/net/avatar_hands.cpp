#include "net/avatar_hands.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "interact/procedural_hand.h"

namespace tsg {
namespace {

// `count` finite numbers, or nothing.
std::optional<std::vector<double>> numbers(const msgpack::Value* v, std::size_t count) {
  if (!v || !v->is_array() || v->as_array().size() != count) return std::nullopt;
  std::vector<double> out;
  for (const msgpack::Value& x : v->as_array()) {
    if (!x.is_number() || !std::isfinite(x.as_double())) return std::nullopt;
    out.push_back(x.as_double());
  }
  return out;
}

// The procedural hand's frame (fingers +x, back +y) in OpenXR's wrist frame (fingers -z, back
// +y): a quarter turn about y.
const Quat procedural_to_wrist = yaw_rotation(std::acos(0.0));

}  // namespace

ScenePose read_scene_pose(const msgpack::Value& value) {
  const auto n = numbers(&value, 10);
  if (!n) throw std::invalid_argument("scene: not 10 finite numbers (position, rotation, scale)");
  const std::vector<double>& a = *n;
  ScenePose p{{a[0], a[1], a[2]}, {a[3], a[4], a[5], a[6]}, {a[7], a[8], a[9]}};
  if (std::abs(squared_norm(p.rotation) - 1) > 1e-3)
    throw std::invalid_argument("scene: the rotation is not a unit quaternion");
  if (!(p.scale.x > 0 && p.scale.y > 0 && p.scale.z > 0))
    throw std::invalid_argument("scene: a scale that is not positive");
  p.rotation = normalised(p.rotation);
  return p;
}

msgpack::Value scene_pose_value(const ScenePose& p) {
  return msgpack::Array{p.position.x,  p.position.y,  p.position.z, p.rotation[0], p.rotation[1],
                        p.rotation[2], p.rotation[3], p.scale.x,    p.scale.y,     p.scale.z};
}

Vec3d room_to_nm(const ScenePose& p, Vec3d room) {
  const Vec3d local = rotate(conjugate(p.rotation), room - p.position);
  return {local.x / p.scale.x, local.y / p.scale.y, local.z / p.scale.z};
}

Vec3d nm_to_room(const ScenePose& p, Vec3d nm) {
  return p.position + rotate(p.rotation, {nm.x * p.scale.x, nm.y * p.scale.y, nm.z * p.scale.z});
}

ScenePose fitted_scene_pose(const std::vector<Vec3d>& nm) {
  Vec3d lo{}, hi{};
  if (!nm.empty()) lo = hi = nm[0];
  for (const Vec3d& x : nm) {
    lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
    hi = {std::max(hi.x, x.x), std::max(hi.y, x.y), std::max(hi.z, x.z)};
  }
  const double extent = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z, 1e-6});
  const double s = 1.0 / extent;
  const Vec3d centre = (lo + hi) * 0.5;
  return {Vec3d{0, 1.4, -1.0} - centre * s, {0, 0, 0, 1}, {s, s, s}};
}

std::array<std::optional<Pose>, 2> avatar_hands(const msgpack::Value& avatar) {
  std::array<std::optional<Pose>, 2> out;
  const msgpack::Value* components = avatar.is_map() ? avatar.find("components") : nullptr;
  if (!components || !components->is_array()) return out;
  for (const msgpack::Value& c : components->as_array()) {
    const msgpack::Value* name = c.is_map() ? c.find("name") : nullptr;
    if (!name || !name->is_string()) continue;
    const std::string& n = name->as_string();
    if (n != "hand.left" && n != "hand.right") continue;
    const auto position = numbers(c.find("position"), 3);
    const auto rotation = numbers(c.find("rotation"), 4);
    if (!position || !rotation) continue;
    const Quat q{(*rotation)[0], (*rotation)[1], (*rotation)[2], (*rotation)[3]};
    if (const double q2 = squared_norm(q); !(q2 > 0.5 && q2 < 2)) continue;  // not a rotation
    out[n == "hand.left" ? 0 : 1] = Pose{{(*position)[0], (*position)[1], (*position)[2]},
                                         normalised(q)};
  }
  return out;
}

Vec3d RoomToHands::point(Vec3d room) const {
  return (room_to_nm(pose, room) * (1 / nm_per_length) - config.origin) * (1 / config.scale);
}

double RoomToHands::length(double metres) const {
  const double metres_per_nm = std::cbrt(pose.scale.x * pose.scale.y * pose.scale.z);
  return metres / metres_per_nm / nm_per_length / config.scale;
}

HandSkeleton hand_in_room(Hand side, const Pose& wrist, const RoomToHands& map) {
  HandSkeleton s = procedural_hand(side, {0, 0, 0});
  const Quat turn = multiply(wrist.orientation, procedural_to_wrist);
  const Quat to_scene = multiply(conjugate(map.pose.rotation), turn);
  for (JointPose& j : s) {
    j.position = map.point(wrist.position + rotate(turn, j.position));
    j.orientation = multiply(to_scene, j.orientation);
    j.radius = map.length(j.radius);
  }
  return s;
}

TrackedHand AvatarHands::sample(Hand hand, double) {
  const std::size_t k = std::size_t(hand);
  TrackedHand out{now_[k], true, moved_across_[k]};
  moved_across_[k] = false;
  return out;
}

void AvatarHands::set(Hand hand, const std::optional<Pose>& room, const RoomToHands& map) {
  const std::size_t k = std::size_t(hand);
  now_[k] = room ? hand_in_room(hand, *room, map) : parked_[k];
  moved_across_[k] = moved_across_[k] || is_parked_[k] != !room;
  is_parked_[k] = !room;
}

void AvatarHands::park() {
  for (Hand h : {Hand::left, Hand::right}) set(h, std::nullopt, {});
}

}  // namespace tsg
