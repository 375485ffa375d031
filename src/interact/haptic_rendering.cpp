#include "interact/haptic_rendering.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include "core/error.h"

namespace tsg {

template <>
const ParameterTable<HapticMapping>& parameters<HapticMapping>() {
  using M = HapticMapping;
  static const ParameterTable<M> table{
      "haptics",
      {{"force_full", &M::force_full, "force", positive, "force at full pressure"},
       {"speed_full", &M::speed_full, "diameters/cycle", positive,
        "sliding speed at full vibration frequency"},
       {"b_low", &M::b_low, "Angstrom^2", any_finite, "B-factor mapped to the lowest amplitude"},
       {"b_high", &M::b_high, "Angstrom^2", any_finite,
        "B-factor mapped to the full amplitude (> b_low)"},
       {"five_levels", &M::five_levels, "", any_finite,
        "the thesis's quantisation: 0, 64, 128, 192, 255"},
       {"servo_interval_s", &M::servo_interval_s, "s", non_negative,
        "the pressure servo is updated at most this often"},
       {"servo_hysteresis", &M::servo_hysteresis, "of 255", from_to(0, 255),
        "and only when the wanted pressure moved this far"},
       {"hold_frames", &M::hold_frames, "frames", non_negative,
        "frames without contact that keep the last feedback (crossing between parts)"}}};
  return table;
}

void validate(const HapticMapping& m) {
  check_ranges(m, "haptics: ");
  if (!(m.b_high > m.b_low))
    throw ParameterError("haptics: b_high must be greater than b_low, got " + number(m.b_high) +
                         " and " + number(m.b_low));
}

std::uint8_t HapticRenderer::level(double fraction) const {
  fraction = std::clamp(fraction, 0.0, 1.0);
  if (map_.five_levels) return std::uint8_t(std::min(255.0, std::round(fraction * 4) * 64));
  return std::uint8_t(std::lround(fraction * 255));
}

HapticCommand HapticRenderer::frame(const HapticContact& c, double time_s) {
  HapticCommand want{part_, 0, 0, 0};
  if (c.touching) {
    frames_without_contact_ = 0;
    want.frequency = level(c.sliding_speed / map_.speed_full);
    want.amplitude = level((c.b_factor - map_.b_low) / (map_.b_high - map_.b_low));
    want.pressure = level(c.force / map_.force_full);
    // A light touch is still felt: at least the lowest non-zero level of amplitude.
    if (want.amplitude == 0) want.amplitude = level(0.25);
  } else if (++frames_without_contact_ <= map_.hold_frames) {
    want = last_;  // between two parts: keep what was felt
  }
  HapticCommand out = want;
  // The servo: pressure changes only after servo_interval_s and by at least the hysteresis
  // (release to zero is always allowed once the interval has passed).
  const bool due = time_s - servo_time_ >= map_.servo_interval_s;
  const bool moved = std::abs(int(want.pressure) - int(last_.pressure)) >= map_.servo_hysteresis ||
                     (want.pressure == 0 && last_.pressure != 0);
  if (due && moved) {
    servo_time_ = time_s;
  } else {
    out.pressure = last_.pressure;
  }
  last_ = out;
  return out;
}

}  // namespace tsg
