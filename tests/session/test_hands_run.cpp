// The shipped hand scenes replayed with their recordings: the glove's simulated stick receives
// every command; the push bends the filament and reports the lost tracking; the pinch lifts the
// free end and lets go; the sweep's amplitude rises on the rough filament without dropping in
// the gap. Tracking time comes from the clock: a late frame runs the cycles of the frames it
// missed, a very late one at most four frames', and dropped frames end where the whole replay
// does. Two users' hands, each user's feedback to their own device. A scene's [hands] and
// [haptics] tables and their errors.
#include <gtest/gtest.h>

#include <algorithm>

#include "backends/registry.h"
#include "interact/haptic_device.h"
#include "interact/procedural_hand.h"
#include "session/hands_run.h"

namespace tsg::test {
namespace {

const std::string examples = TSG_EXAMPLES_DIR;

TEST(HandsRun, PushBendsTheFilamentReportsLostTrackingAndFeedsTheStick) {
  const Scene scene = load_scene(examples + "/hands_push.toml");
  ReplaySource source(read_recording(examples + "/recordings/hand_push.hands"));
  const std::unique_ptr<HapticDevice> stick = open_simulated_device();
  FrameClock clock(scene.hands.frame_rate_hz);
  HandsRun run(scene, source, make_backend("cpu", {1}), stick.get(), clock);
  const std::uint32_t middle = scene.objects[0].nodes.particles[20];
  const double y0 = scene.system.nodes.position[middle].y;
  double lowest = y0;
  std::size_t sent = 0;
  int index_pressed_frames = 0;
  std::vector<std::string> events;
  while (!run.done()) {
    clock.next();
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
  FrameClock clock(scene.hands.frame_rate_hz);
  HandsRun run(scene, source, make_backend("cpu", {1}), nullptr, clock);
  const std::uint32_t end = scene.objects[0].nodes.particles.back();
  const double y0 = scene.system.nodes.position[end].y;
  double highest = y0;
  std::size_t most_held = 0;
  while (!run.done()) {
    clock.next();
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
            0.5 * (highest - y0))
      << "springs back once released";
}

TEST(HandsRun, SweepFeelsTheRoughFilamentAndKeepsFeedbackAcrossTheGap) {
  const Scene scene = load_scene(examples + "/hands_sweep.toml");
  ReplaySource source(read_recording(examples + "/recordings/hand_sweep.hands"));
  FrameClock clock(scene.hands.frame_rate_hz);
  HandsRun run(scene, source, make_backend("cpu", {1}), nullptr, clock);
  int smooth_amplitude = 0, rough_amplitude = 0, touching_frames = 0, untouched_frames = 0;
  bool dropped = false, started = false;
  double speed = 0;
  while (!run.done()) {
    clock.next();
    const HandsFrame f = run.frame();
    const HapticSiteFrame& index = f.hands[1]->sites[index_site];
    const double z =
        run.hand(Hand::right)->position[run.hand(Hand::right)->sites[index_site].back()].z;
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

// Two users (the server's remote users): each brings a hand, each hand's feedback goes to its own
// user's device only, and a user's events carry their name.
TEST(HandsRun, EachUsersFeedbackGoesToTheirOwnDevice) {
  const Scene scene = load_scene(examples + "/hands_push.toml");
  ProceduralSource pushing(gesture_script("push"), Hand::right);
  PointerSource away(Hand::left);
  away.set({0, 0.5, 0}, false);  // 50 diameters above the filament: never touches it
  std::unique_ptr<HapticDevice> a = open_simulated_device(), b = open_simulated_device();
  FrameClock clock(scene.hands.frame_rate_hz);
  HandsRun run(scene, {{&pushing, a.get(), "ann"}, {&away, b.get(), "bob"}},
               make_backend("cpu", {1}), clock);
  ASSERT_TRUE(run.hand(Hand::right, 0) && run.hand(Hand::left, 1));
  EXPECT_FALSE(run.hand(Hand::left, 0) || run.hand(Hand::right, 1));
  EXPECT_EQ(run.scene().system.nodes.size(), scene.system.nodes.size() +
                                                 run.hand(Hand::right, 0)->nodes.size() +
                                                 run.hand(Hand::left, 1)->nodes.size());
  int ann_pressed = 0, bob_touched = 0;
  std::vector<std::string> events;
  const auto frames = std::size_t(gesture_script("push").duration_s * scene.hands.frame_rate_hz);
  for (std::size_t i = 0; i < frames; ++i) {
    clock.next();
    const HandsFrame f = run.frame();
    ASSERT_EQ(f.hands.size(), 4u);
    EXPECT_EQ(f.commands_sent, 12u) << "six sites per hand, two hands";
    ann_pressed += f.hands[1]->sites[index_site].command.pressure > 0;
    for (const HapticSiteFrame& site : f.hands[2]->sites) bob_touched += site.contact.touching;
    events.insert(events.end(), run.events().begin(), run.events().end());
    run.events().clear();
  }
  EXPECT_FALSE(run.done()) << "bob's pointer runs as long as he likes";
  EXPECT_GT(ann_pressed, 30);
  EXPECT_EQ(bob_touched, 0);
  ASSERT_FALSE(events.empty());
  for (const std::string& e : events) EXPECT_EQ(e.rfind("ann: right hand: ", 0), 0u) << e;
  EXPECT_NE(a->summary().find("decoded " + std::to_string(6 * frames)), std::string::npos)
      << a->summary();
  EXPECT_NE(b->summary().find("decoded " + std::to_string(6 * frames)), std::string::npos)
      << b->summary();
}

TEST(HandsRun, TrackingTimeComesFromTheClock) {
  const Scene scene = load_scene(examples + "/hands_push.toml");
  const std::uint64_t per_frame = scene.hands.cycles_per_frame;
  const double period = 1 / scene.hands.frame_rate_hz;
  ProceduralSource source(gesture_script("push"), Hand::right);
  ManualClock clock;
  clock.set(7.0);  // the run starts at tracking time 0 whatever the clock says
  HandsRun run(scene, source, make_backend("cpu", {1}), nullptr, clock);
  clock.set(7.0 + 3 * period);  // three frame periods late
  HandsFrame f = run.frame();
  EXPECT_EQ(f.frame, 1u);
  EXPECT_NEAR(f.time_s, 3 * period, 1e-12);
  EXPECT_EQ(f.run.cycles, 3 * per_frame);
  EXPECT_EQ(f.dropped_s, 0);
  f = run.frame();  // the clock stood still: nothing to catch up
  EXPECT_EQ(f.run.cycles, 0u);
  EXPECT_NEAR(f.time_s, 3 * period, 1e-12);
  clock.set(7.0 + 103 * period);  // a hundred periods late: four frames' cycles, the rest dropped
  f = run.frame();
  EXPECT_EQ(f.run.cycles, 4 * per_frame);
  EXPECT_NEAR(f.dropped_s, 96 * period, 1e-9);
  EXPECT_NEAR(f.time_s, 103 * period, 1e-12);
  clock.set(7.0 + 104 * period);  // no debt is carried on
  EXPECT_EQ(run.frame().run.cycles, per_frame);
  EXPECT_EQ(run.scene_run().simulation().cycle(), (3 + 4 + 1) * per_frame);
}

// Half the frames dropped (the clock jumps by two periods each time): the same cycles, the same
// tracking time and the hands where the whole replay leaves them.
TEST(HandsRun, DroppedFramesEndWhereTheWholeReplayDoes) {
  const Scene scene = load_scene(examples + "/hands_push.toml");
  struct End {
    std::uint64_t frames, cycles;
    double time_s;
    std::vector<Vec3d> target;  // where the hand's particles go: the tracked pose
    double off_target;          // how far the simulated particles are from it
  };
  const auto replay = [&](std::uint64_t step) {
    ReplaySource source(read_recording(examples + "/recordings/hand_push.hands"));
    FrameClock clock(scene.hands.frame_rate_hz);
    HandsRun run(scene, source, make_backend("cpu", {1}), nullptr, clock);
    End e{0, 0, 0, {}, 0};
    while (clock.frame() < 120) {
      clock.next(step);
      e.cycles += run.frame().run.cycles;
      ++e.frames;
    }
    e.time_s = run.time_s();
    const ParticleHand& hand = *run.hand(Hand::right);
    e.target = hand.position;
    const NodeState state = run.scene_run().simulation().state();
    for (std::size_t k = 0; k < hand.nodes.size(); ++k)
      e.off_target = std::max(e.off_target, norm(state.position[hand.nodes[k]] - hand.position[k]));
    return e;
  };
  const End whole = replay(1), halves = replay(2);
  EXPECT_EQ(whole.frames, 120u);
  EXPECT_EQ(halves.frames, 60u);
  EXPECT_EQ(halves.cycles, whole.cycles);
  EXPECT_EQ(whole.cycles, 120 * scene.hands.cycles_per_frame);
  EXPECT_EQ(halves.time_s, whole.time_s);
  EXPECT_EQ(halves.target, whole.target);
  EXPECT_LT(whole.off_target, 1e-3);
  EXPECT_LT(halves.off_target, 1e-3);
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
)",
                              "hands.toml");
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
  EXPECT_NE(error("[haptics]\nparts_left = [1, 2, 3, 4, 5, 256]").find("0 to 255"),
            std::string::npos);
  EXPECT_NE(error("[hands.grab]\npinch_open_m = 0.001").find("pinch_open_m"), std::string::npos);
  EXPECT_NE(error("[haptics]\nb_high = 1").find("b_high"), std::string::npos);
}

}  // namespace
}  // namespace tsg::test
