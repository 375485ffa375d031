#include "xr/headset_hands.h"

namespace tsg {

HeadsetHands::HeadsetHands(const RoomPlacement& placement)
    : start_metres_per_unit_(placement.metres_per_unit) {
  for (Hand h : {Hand::left, Hand::right}) {
    const Vec3d park{h == Hand::left ? -0.35 : 0.35, 0.15, 0};
    hands_[std::size_t(h)] = {procedural_hand(h, to_tracking(placement, park)), false};
  }
}

Vec3d HeadsetHands::to_tracking(const RoomPlacement& now, Vec3d room) const {
  return now.to_scene(room) * start_metres_per_unit_;
}

void HeadsetHands::point(Hand hand, const RoomPlacement& now, Vec3d room, bool pressed) {
  PointerSource& p = pointers_[std::size_t(hand)];
  p.set(to_tracking(now, room), pressed);
  hands_[std::size_t(hand)] = p.sample(hand, 0);
}

}  // namespace tsg
