// The shipped hand scenes replayed with their recordings: the glove's simulated stick receives
// every command; the push bends the filament and reports the lost tracking; the pinch lifts the
// free end and lets go; the sweep's amplitude rises on the rough filament without dropping in
// the gap. A scene's [hands] and [haptics] tables and their errors.
#include <gtest/gtest.h>

#include <algorithm>

#include "backends/registry.h"
#include "interact/haptic_device.h"
#include "scene/hands_run.h"

namespace tsg::test {
namespace {

const std::string examples = TSG_EXAMPLES_DIR;

TEST(HandsRun, PushBendsTheFilamentReportsLostTrackingAndFeedsTheStick) {
  const Scene scene = load_scene(examples + "/hands_push.toml");
  ReplaySource source(read_recording(examples + "/recordings/hand_push.hands"));
  const std::unique_ptr<HapticDevice> stick = open_simulated_device();
  HandsRun run(scene, source, make_backend("cpu", {1}), stick.get());
  const std::uint32_t middle = scene.objects[0].nodes.particles[20];
  const double y0 = scene.system.nodes.position[middle].y;
  double lowest = y0;
  std::size_t sent = 0;
  int index_pressed_frames = 0;
  std::vector<std::string> events;
  while (!run.done()) {
    const HandsFrame f = run.frame();
    sent += f.commands_sent;
    EXPECT_EQ(f.commands_dropped, 0u);
    lowest = std::min(lowest, run.scene_run().simulation().state().position[middle].y);
    index_pressed_frames += f.hands[1]->sites[index_site].command.pressure > 0;
    ASSERT_FALSE(f.hands[0]) << "no left hand in this recording";
    events.insert(events.end(), run.events().begin(), run.events().end());
    run.events().clear();
  }
  EXPECT_EQ(sent, 360u * 6);
  EXPECT_NE(stick->summary().find("decoded 2160 of 2160"), std::string::npos) << stick->summary();
  EXPECT_LT(lowest, y0 - 0.5) << "pushed down by more than half a diameter";
  EXPECT_GT(index_pressed_frames, 30);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_NE(events[0].find("tracking lost"), std::string::npos) << events[0];
  EXPECT_NE(events[0].find("2.20 s"), std::string::npos) << events[0];
  EXPECT_NE(events[1].find("found again"), std::string::npos) << events[1];
}

TEST(HandsRun, PinchLiftsTheFreeEndAndLetsGo) {
  const Scene scene = load_scene(examples + "/hands_pinch.toml");
  ReplaySource source(read_recording(examples + "/recordings/hand_pinch.hands"));
  HandsRun run(scene, source, make_backend("cpu", {1}), nullptr);
  const std::uint32_t end = scene.objects[0].nodes.particles.back();
  const double y0 = scene.system.nodes.position[end].y;
  double highest = y0;
  std::size_t most_held = 0;
  while (!run.done()) {
    const HandsFrame f = run.frame();
    most_held = std::max(most_held, f.hands[1]->held);
    highest = std::max(highest, run.scene_run().simulation().state().position[end].y);
  }
  EXPECT_GT(most_held, 0u);
  EXPECT_GT(highest, y0 + 3.0) << "the 5 cm lift is 5 diameters";
  ASSERT_EQ(run.events().size(), 2u);
  EXPECT_NE(run.events()[0].find("pinch holds"), std::string::npos) << run.events()[0];
  EXPECT_NE(run.events()[1].find("released"), std::string::npos) << run.events()[1];
  run.scene_run().advance(20000);
  EXPECT_LT(std::abs(run.scene_run().simulation().state().position[end].y - y0),
            0.5 * (highest - y0)) << "springs back once released";
}

TEST(HandsRun, SweepFeelsTheRoughFilamentAndKeepsFeedbackAcrossTheGap) {
  const Scene scene = load_scene(examples + "/hands_sweep.toml");
  ReplaySource source(read_recording(examples + "/recordings/hand_sweep.hands"));
  HandsRun run(scene, source, make_backend("cpu", {1}), nullptr);
  int smooth_amplitude = 0, rough_amplitude = 0, touching_frames = 0, untouched_frames = 0;
  bool dropped = false, started = false;
  double speed = 0;
  while (!run.done()) {
    const HandsFrame f = run.frame();
    const HapticSiteFrame& index = f.hands[1]->sites[index_site];
    const double z = run.hand(Hand::right)->position[run.hand(Hand::right)->sites[index_site].back()].z;
    if (index.contact.touching) {
      ++touching_frames;
      speed = std::max(speed, index.contact.sliding_speed);
      if (z < -3) smooth_amplitude = std::max(smooth_amplitude, int(index.command.amplitude));
      if (z > 4) rough_amplitude = std::max(rough_amplitude, int(index.command.amplitude));
    } else if (started && z > -1.5 && z < 2.0) {
      ++untouched_frames;  // in the gap
    }
    started = started || index.contact.touching;
    if (started && z > -8 && z < 8 && index.command.amplitude == 0) dropped = true;
  }
  EXPECT_GT(touching_frames, 100);
  EXPECT_GT(untouched_frames, 0) << "the gap is real: the fingertip touches nothing there";
  EXPECT_FALSE(dropped) << "the feedback holds across the gap";
  EXPECT_GT(rough_amplitude, smooth_amplitude);
  EXPECT_GT(speed, 0.0005) << "sliding is felt";
}

TEST(HandsRun, SceneTablesAndTheirErrors) {
  const Scene s = parse_scene(R"(
[hands]
scale = 50
origin = [1, 2, 3]
cycles_per_frame = 7
[hands.grab]
radius = 3
[haptics]
five_levels = false
parts_right = [1, 2, 3, 4, 5, 0xFF]
[[object]]
name = "a"
n_sections = 2
b_factor = 33
)", "hands.toml");
  EXPECT_EQ(s.hands.hand.scale, 50);
  EXPECT_EQ(s.hands.hand.origin, (Vec3d{1, 2, 3}));
  EXPECT_EQ(s.hands.cycles_per_frame, 7u);
  EXPECT_EQ(s.hands.grab.radius, 3);
  EXPECT_FALSE(s.hands.haptic.five_levels);
  EXPECT_EQ(s.hands.parts_right[5], 0xFF);
  EXPECT_EQ(s.objects[0].b_factor, 33);
  const auto error = [](const std::string& text) {
    try {
      parse_scene(text + "\n[[object]]\nname = \"a\"\nn_sections = 2\n", "bad.toml");
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error("[hands]\nscael = 3").find("did you mean 'scale'"), std::string::npos);
  EXPECT_NE(error("[hands]\nscale = -1").find("bad.toml:2"), std::string::npos);
  EXPECT_NE(error("[haptics]\nparts_left = [1, 2]").find("6 part IDs"), std::string::npos);
  EXPECT_NE(error("[haptics]\nparts_left = [1, 2, 3, 4, 5, 256]").find("0 to 255"), std::string::npos);
  EXPECT_NE(error("[hands.grab]\npinch_open_m = 0.001").find("pinch_open_m"), std::string::npos);
  EXPECT_NE(error("[haptics]\nb_high = 1").find("b_high"), std::string::npos);
}

}  // namespace
}  // namespace tsg::test
