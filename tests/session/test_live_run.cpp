// The live run on its worker thread: every build takes a fresh backend from the factory, the
// hands' tracking time is the clock's since the (re)start, and a batch runs what start asked.
#include <gtest/gtest.h>

#include "backends/registry.h"
#include "interact/procedural_hand.h"
#include "session/live_run.h"

namespace tsg::test {
namespace {

TEST(LiveRun, ResetTakesAFreshBackendAndRestartsTrackingTime) {
  const Scene scene = load_scene(std::string(TSG_EXAMPLES_DIR) + "/hands_push.toml");
  ProceduralSource source(gesture_script("push"), Hand::right);
  ManualClock clock;
  int made = 0;
  LiveRun live(scene,
               [&] {
                 ++made;
                 return make_backend("cpu", {1});
               },
               clock, {{&source, nullptr, ""}});
  EXPECT_EQ(made, 1);
  clock.set(0.5);
  live.start(40);
  live.finish();
  ASSERT_TRUE(live.hands_frame());
  EXPECT_EQ(live.hands_frame()->time_s, 0.5);
  EXPECT_EQ(live.hands_frame()->run.cycles, 40u);
  EXPECT_EQ(live.simulation().cycle(), 40u);

  live.reset();
  EXPECT_EQ(made, 2);
  EXPECT_EQ(live.simulation().cycle(), 0u);
  EXPECT_FALSE(live.hands_frame());
  clock.set(0.75);
  live.start(10);
  live.finish();
  EXPECT_EQ(live.hands_frame()->time_s, 0.25) << "tracking time counts from the reset";
  live.start(0);  // nothing to run: no hands frame either
  live.finish();
  EXPECT_EQ(live.hands_frame()->frame, 1u);
  EXPECT_EQ(live.simulation().cycle(), 10u);
}

}  // namespace
}  // namespace tsg::test
