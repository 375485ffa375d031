// Haptic rendering for one haptic node (a fingertip or a wrist; SPEC section 5): from what the
// node's particles touch in a frame to the glove part's command. Pressure follows the pressing
// force, vibration frequency the finger's speed along the surface, vibration amplitude the
// touched part's mean B-factor (or roughness). docs/haptics.md gives every mapping.
#pragma once

#include <cstdint>

#include "core/parameters.h"
#include "interact/twelite.h"

namespace tsg {

// What the node felt during one frame (summed over its particles and the frame's cycles).
struct HapticContact {
  bool touching = false;
  double force = 0;          // magnitude of the summed contact force (simulation units)
  double sliding_speed = 0;  // node speed along the surface (diameters per cycle)
  double b_factor = 0;       // of the touched grain or object (Angstrom^2)
};

struct HapticMapping {
  double force_full = 0.05;        // force at full pressure
  double speed_full = 0.05;        // sliding speed at full frequency
  double b_low = 10, b_high = 80;  // B-factors mapped to the lowest and the full amplitude
  bool five_levels = true;         // the thesis's quantisation: 0, 64, 128, 192, 255
  double servo_interval_s = 0.1;   // the pressure servo is slow: updated at most this often,
  int servo_hysteresis = 32;       // and only when the wanted value moved this far (of 255)
  int hold_frames = 3;  // a frame or a few without contact (crossing from one part to the next)
                        // keep the last feedback: the thesis's enter/exit counter
};

// ParameterError naming the first bad value (force_full, speed_full > 0; b_high > b_low; a
// servo interval >= 0; hysteresis within 0..255; hold_frames >= 0).
template <>
const ParameterTable<HapticMapping>& parameters<HapticMapping>();
void validate(const HapticMapping& m);

class HapticRenderer {
 public:
  HapticRenderer(std::uint8_t part, HapticMapping mapping)  // validates the mapping
      : part_(part), map_(mapping), last_{part, 0, 0, 0} {
    validate(map_);
  }
  // The command for this frame at time_s.
  HapticCommand frame(const HapticContact& contact, double time_s);

 private:
  std::uint8_t level(double fraction) const;
  std::uint8_t part_;
  HapticMapping map_;
  HapticCommand last_{};
  int frames_without_contact_ = 0;
  double servo_time_ = -1e300;
};

}  // namespace tsg
