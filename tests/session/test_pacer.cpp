// The clocks and the pacer: whole frame periods give whole frames' cycles, fractions carry
// over, a late frame runs the cycles of the frames it missed, a very late one at most
// max_frames' worth with the rest dropped and no debt left, a pause owes nothing.
#include <gtest/gtest.h>

#include "core/error.h"
#include "session/pacer.h"

namespace tsg::test {
namespace {

TEST(Clock, FramesAreWholeAndTimesNeverGoBack) {
  FrameClock frames(90);
  frames.next(900);
  EXPECT_EQ(frames.now_s(), 10.0);  // 900 / 90 exactly, not a sum of rounded periods
  EXPECT_THROW(FrameClock(0), ParameterError);
  ManualClock manual;
  manual.set(2.5);
  EXPECT_EQ(manual.now_s(), 2.5);
  EXPECT_THROW(manual.set(2.0), ParameterError);
  EXPECT_THROW(manual.set(std::nan("")), ParameterError);
  const SteadyClock wall;
  const double t0 = wall.now_s();
  EXPECT_GE(wall.now_s(), t0);
}

TEST(Pacer, EveryFramePeriodRunsOneFramesCycles) {
  FrameClock clock(90);
  Pacer pacer(clock, 1 / 90.0, 100);
  EXPECT_EQ(pacer.tick().cycles, 0u) << "no time has passed";
  for (int f = 1; f <= 10000; ++f) {
    clock.next();
    const Tick t = pacer.tick();
    ASSERT_EQ(t.cycles, 100u) << "frame " << f;
    ASSERT_EQ(t.dropped_s, 0);
    ASSERT_EQ(t.time_s, clock.now_s());
  }
}

TEST(Pacer, FractionsOfAPeriodCarryOver) {
  ManualClock clock;
  Pacer pacer(clock, 0.1, 3);
  std::uint64_t total = 0;
  std::vector<std::uint64_t> first;
  for (int k = 1; k <= 200; ++k) {  // half periods: 1.5 cycles each
    clock.set(0.05 * k);
    const std::uint64_t c = pacer.tick().cycles;
    if (k <= 4) first.push_back(c);
    total += c;
  }
  EXPECT_EQ(first, (std::vector<std::uint64_t>{1, 2, 1, 2}));
  EXPECT_EQ(total, 300u);
}

TEST(Pacer, ALateFrameRunsTheFramesItMissedAndAVeryLateOneIsBounded) {
  FrameClock clock(60);
  Pacer pacer(clock, 1 / 60.0, 10, 4);
  clock.next(3);  // two frames dropped
  EXPECT_EQ(pacer.tick().cycles, 30u);
  clock.next(4);
  EXPECT_EQ(pacer.tick().cycles, 40u);  // max_frames late: still all of it
  clock.next(1000);                     // the machine stalled
  const Tick late = pacer.tick();
  EXPECT_EQ(late.cycles, 40u);
  EXPECT_NEAR(late.dropped_s, 996 / 60.0, 1e-9);
  // No burst follows: the time dropped is not owed, whatever the stalls.
  for (int k = 0; k < 50; ++k) {
    clock.next(5);
    ASSERT_EQ(pacer.tick().cycles, 40u);
    clock.next();
    ASSERT_EQ(pacer.tick().cycles, 10u);
  }
}

// A caller that keeps its frame rate gives a budget: what is owed beyond it is dropped, not
// carried, and the pace resumes when the budget allows it.
TEST(Pacer, ABudgetDropsWhatItCannotRun) {
  FrameClock clock(60);
  Pacer pacer(clock, 1 / 60.0, 10);
  clock.next(2);
  const Tick t = pacer.tick(15);
  EXPECT_EQ(t.cycles, 15u);
  EXPECT_NEAR(t.dropped_s, 0.5 / 60, 1e-12);
  clock.next();
  EXPECT_EQ(pacer.tick(15).cycles, 10u);
  clock.next(3);
  EXPECT_EQ(pacer.tick().cycles, 30u);
}

TEST(Pacer, APauseOwesNothingAndTheRateCanChange) {
  FrameClock clock(60);
  Pacer pacer(clock, 1 / 60.0, 10);
  clock.next(2);
  EXPECT_EQ(pacer.tick().cycles, 20u);
  clock.next(30);  // paused for half a second
  pacer.restart();
  clock.next();
  EXPECT_EQ(pacer.tick().cycles, 10u);
  pacer.set_cycles_per_frame(25);
  clock.next(2);
  EXPECT_EQ(pacer.tick().cycles, 50u);
  pacer.set_cycles_per_frame(0);  // a frame rate with no simulation (drawing alone)
  clock.next(2);
  EXPECT_EQ(pacer.tick().cycles, 0u);
  EXPECT_THROW(Pacer(clock, 0, 10), ParameterError);
  EXPECT_THROW(Pacer(clock, 1, 10, 0), ParameterError);
}

}  // namespace
}  // namespace tsg::test
