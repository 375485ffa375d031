// The headset's hands as a TrackingSource for HandsRun: each frame the VR loop sets what the
// runtime tracked (XR_EXT_hand_tracking), or a pointer hand at each controller's aim pose that
// pinches while its trigger is held (as the desktop's mouse hand does). Before a hand is first
// seen it is parked, untracked, beside the user's knees, out of the scene's way.
#pragma once

#include <array>

#include "interact/procedural_hand.h"
#include "xr/room.h"

namespace tsg {

class HeadsetHands final : public TrackingSource {
 public:
  // `placement`: the scene's placement at the start, which fixes the hands' tracking space
  // (xr/hand_tracking.h).
  explicit HeadsetHands(const RoomPlacement& placement);
  TrackedHand sample(Hand hand, double) override { return hands_[std::size_t(hand)]; }
  bool present(Hand) const override { return true; }
  double duration_s() const override { return 1e300; }  // as long as the headset is on

  // Room metres -> the hands' tracking space, with the placement now.
  Vec3d to_tracking(const RoomPlacement& now, Vec3d room) const;
  double start_metres_per_unit() const { return start_metres_per_unit_; }

  void set(Hand hand, const TrackedHand& tracked) { hands_[std::size_t(hand)] = tracked; }
  // Tracking lost: the hand stays where it was, untracked.
  void lose(Hand hand) { hands_[std::size_t(hand)].tracked = false; }
  // The controller's pointer hand: its index tip at `room`, pinching while `pressed`.
  void point(Hand hand, const RoomPlacement& now, Vec3d room, bool pressed);
  const TrackedHand& hand(Hand hand) const { return hands_[std::size_t(hand)]; }

 private:
  double start_metres_per_unit_;
  std::array<TrackedHand, 2> hands_;
  std::array<PointerSource, 2> pointers_{PointerSource(Hand::left), PointerSource(Hand::right)};
};

}  // namespace tsg
