// Haptic rendering: each mapping goes the right way, boundaries keep the feedback, the servo's
// rate limit and hysteresis hold.
#include <gtest/gtest.h>

#include "interact/haptic_rendering.h"

namespace tsg::test {
namespace {

HapticContact touch(double force, double speed, double b) { return {true, force, speed, b}; }

TEST(HapticRendering, PressureFrequencyAndAmplitudeFollowTheirCauses) {
  HapticMapping m;
  m.five_levels = false;
  m.servo_interval_s = 0;
  m.servo_hysteresis = 0;
  HapticRenderer light(1, m), hard(1, m), slow(1, m), fast(1, m), smooth(1, m), rough(1, m);
  EXPECT_GT(hard.frame(touch(0.04, 0.01, 30), 0).pressure,
            light.frame(touch(0.01, 0.01, 30), 0).pressure);
  EXPECT_GT(fast.frame(touch(0.02, 0.04, 30), 0).frequency,
            slow.frame(touch(0.02, 0.01, 30), 0).frequency);
  EXPECT_GT(rough.frame(touch(0.02, 0.01, 75), 0).amplitude,
            smooth.frame(touch(0.02, 0.01, 20), 0).amplitude);
  HapticRenderer none(1, m);
  const HapticCommand off = none.frame({}, 0);
  EXPECT_EQ(off.frequency + off.amplitude + off.pressure, 0);
  EXPECT_EQ(off.part, 1);
}

TEST(HapticRendering, FiveLevels) {
  HapticMapping m;
  m.servo_interval_s = 0;
  m.servo_hysteresis = 0;
  for (double f : {0.0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.09}) {
    HapticRenderer r(1, m);
    const int p = r.frame(touch(f, 0, 30), 0).pressure;
    EXPECT_TRUE(p == 0 || p == 64 || p == 128 || p == 192 || p == 255) << p;
  }
}

TEST(HapticRendering, CrossingFromOnePartToTheNextKeepsTheFeedback) {
  HapticMapping m;  // hold_frames = 3
  HapticRenderer r(1, m);
  const HapticCommand on = r.frame(touch(0.03, 0.02, 50), 0.0);
  ASSERT_GT(on.amplitude, 0);
  for (int k = 1; k <= m.hold_frames; ++k) {  // between the two parts: no contact for a moment
    const HapticCommand gap = r.frame({}, 0.011 * k);
    EXPECT_EQ(gap.amplitude, on.amplitude);
    EXPECT_EQ(gap.frequency, on.frequency);
  }
  EXPECT_GT(r.frame(touch(0.03, 0.02, 50), 0.05).amplitude, 0);  // and on the next part
  for (int k = 0; k <= m.hold_frames; ++k) r.frame({}, 0.06 + 0.011 * k);
  EXPECT_EQ(r.frame({}, 0.2).amplitude, 0);  // really gone: off
}

TEST(HapticRendering, ServoIsRateLimitedWithHysteresis) {
  HapticMapping m;
  m.five_levels = false;  // servo_interval_s 0.1, hysteresis 32
  HapticRenderer r(1, m);
  double t = 0;
  int changes = 0, last = r.frame(touch(0.01, 0, 30), t).pressure;
  for (int k = 1; k <= 90; ++k) {  // one second at 90 Hz, the wanted pressure jumping about
    t = k / 90.0;
    const int p = r.frame(touch(k % 2 ? 0.045 : 0.005, 0, 30), t).pressure;
    changes += p != last;
    last = p;
  }
  EXPECT_LE(changes, 11);  // at most one change per 0.1 s
  HapticRenderer steady(1, m);
  const int first = steady.frame(touch(0.020, 0, 30), 0).pressure;
  EXPECT_EQ(steady.frame(touch(0.024, 0, 30), 1.0).pressure, first);  // within the hysteresis
  EXPECT_NE(steady.frame(touch(0.045, 0, 30), 2.0).pressure, first);  // beyond it
}

}  // namespace
}  // namespace tsg::test
