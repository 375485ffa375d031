#include "interact/haptic_rendering.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include "core/error.h"

namespace tsg {

void validate(const HapticMapping& m) {
  require_positive("haptics force_full", m.force_full);
  require_positive("haptics speed_full", m.speed_full);
  if (!(m.b_high > m.b_low))
    throw ParameterError("haptics b_high must be greater than b_low, got " + number(m.b_high) +
                         " and " + number(m.b_low));
  if (!(m.servo_interval_s >= 0) || !std::isfinite(m.servo_interval_s))
    throw ParameterError("haptics servo_interval_s must be finite and >= 0, got " +
                         number(m.servo_interval_s));
  if (m.servo_hysteresis < 0 || m.servo_hysteresis > 255)
    throw ParameterError("haptics servo_hysteresis must be within 0 to 255, got " +
                         std::to_string(m.servo_hysteresis));
  if (m.hold_frames < 0)
    throw ParameterError("haptics hold_frames must be >= 0, got " + std::to_string(m.hold_frames));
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
