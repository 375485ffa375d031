// Grabbing with a hand (SPEC section 5): a pinch (thumb and index tips together) or a fist
// (fingertips curled to the palm) attaches the object particles near the grab point through
// trap springs that follow the hand; opening the hand releases them. Closing and opening have
// separate thresholds (hysteresis) so that tracking noise does not flicker the grab.
#pragma once

#include <cstdint>
#include <vector>

#include "core/simulation.h"
#include "interact/hand_skeleton.h"
#include "interact/particle_hand.h"

namespace tsg {

struct GrabConfig {
  double pinch_close_m = 0.025, pinch_open_m = 0.04;  // thumb tip to index tip
  double fist_close_m = 0.05, fist_open_m = 0.07;     // mean of the four fingertips to the palm
  double radius = 2;        // particles this close to the grab point are taken (simulation units)
  double stiffness = 0.02;  // of each trap spring
};
template <>
const ParameterTable<GrabConfig>& parameters<GrabConfig>();
void validate(const GrabConfig& c);

enum class Gesture { open, pinch, fist };
const char* to_string(Gesture g);

// The gesture of a skeleton, given the one before (hysteresis).
Gesture classify(const HandSkeleton& s, const GrabConfig& c, Gesture previous);
// Where a gesture holds (tracking space): between thumb and index tips, or the palm.
Vec3d grab_point(const HandSkeleton& s, Gesture g);

class Grabber {
 public:
  // Before a frame: the hand's skeleton at the frame's end decides the gesture. On closing,
  // the free particles within `radius` of the grab point (not fixed, not `exclude`d object ids)
  // are trapped, each keeping its offset from the grab point; while closed the traps follow
  // the grab point; on opening they are removed.
  void update(Simulation& sim, const HandSkeleton& next, const HandConfig& hand,
              const GrabConfig& grab, const std::vector<std::uint32_t>& exclude_objects);
  Gesture gesture() const { return gesture_; }
  const std::vector<std::uint32_t>& held() const { return held_; }

 private:
  Gesture gesture_ = Gesture::open;
  std::vector<std::uint32_t> held_;
  std::vector<std::size_t> traps_;
  std::vector<Vec3d> offsets_;
};

}  // namespace tsg
