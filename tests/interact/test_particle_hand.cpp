// Particle hands: they follow a scripted motion exactly, push a filament without being pushed,
// grab it with a pinch and let it go; the procedural gestures and their gesture classes; the
// haptic sites feel harder presses, faster slides and higher B-factors.
#include <gtest/gtest.h>

#include <algorithm>

#include "backends/registry.h"
#include "core/error.h"
#include "interact/grab.h"
#include "interact/hand_haptics.h"
#include "interact/procedural_hand.h"
#include "model/centre_line.h"
#include "model/tensegrity.h"

namespace tsg::test {
namespace {

constexpr HandConfig config{100, {0, 0, 0}, 1, 4, 1};

TEST(ParticleHand, ParticlesSitOnTheBonesWithTheJointsRadii) {
  System s;
  const HandSkeleton open = procedural_hand(Hand::right, {0, 0, 0});
  const ParticleHand hand = add_particle_hand(s, Hand::right, open, config, 7);
  ASSERT_EQ(hand.nodes.size(), s.nodes.size());
  EXPECT_GT(hand.nodes.size(), 40u);
  for (std::size_t i = 0; i < hand.nodes.size(); ++i) {
    const std::uint32_t n = hand.nodes[i];
    EXPECT_TRUE(s.nodes.fixed[n]);
    EXPECT_EQ(s.nodes.object[n], 7u);
    EXPECT_EQ(s.nodes.contact_scale[n], 4.0);
    const ParticleHand::Particle& p = hand.layout[i];
    const double r = (open[p.from].radius * (1 - p.t) + open[p.to].radius * p.t) * 100;
    EXPECT_NEAR(s.nodes.radius[n], r, 1e-12);
  }
  // Every fingertip is a particle of its site, at the tip joint.
  for (auto [site, tip] :
       {std::pair{index_site, index_tip}, {thumb_site, thumb_tip}, {little_site, little_tip}}) {
    bool found = false;
    for (std::size_t m : hand.sites[site])
      found = found || norm(s.nodes.position[hand.nodes[m]] - open[tip].position * 100) < 1e-12;
    EXPECT_TRUE(found) << to_string(HapticSite(site));
  }
  // Neighbours on a bone are at most `spacing` radii apart, so a finger is a closed surface.
  for (std::size_t i = 1; i < hand.layout.size(); ++i)
    if (hand.layout[i].from == hand.layout[i - 1].from &&
        hand.layout[i].to == hand.layout[i - 1].to) {
      EXPECT_LE(norm(s.nodes.position[hand.nodes[i]] - s.nodes.position[hand.nodes[i - 1]]),
                1.0 * s.nodes.radius[hand.nodes[i]] + 1e-9);
    }
  HandSkeleton untracked{};
  EXPECT_THROW(add_particle_hand(s, Hand::left, untracked, config, 8), ParameterError);
}

TEST(ParticleHand, FollowsAScriptedMotionExactly) {
  ProceduralSource source(gesture_script("sweep"));
  System s;
  ParticleHand hand = add_particle_hand(s, Hand::right, source.sample(Hand::right, 0).skeleton,
                                        config, 0);
  Simulation sim(s, make_backend("cpu", {1}), Environment{});
  const std::uint64_t cycles = 20;
  double worst = 0;
  for (int frame = 1; frame <= 30; ++frame) {
    const HandSkeleton next = source.sample(Hand::right, frame / 90.0).skeleton;
    follow(sim, hand, next, config, cycles);
    sim.run(cycles);
    const std::vector<Vec3d> want = particle_positions(hand, next, config);
    const NodeState st = sim.state();
    for (std::size_t i = 0; i < want.size(); ++i)
      worst = std::max(worst, norm(st.position[hand.nodes[i]] - want[i]));
  }
  // 20 float additions of a velocity to positions of magnitude <= 20: 20 x 2 ulp(20) = 8e-5;
  // each frame starts again from the exact position.
  EXPECT_LT(worst, 8e-5);
}

// A tensegrity filament along z under the index tip, clamped at both ends.
struct Bench {
  System system;
  ObjectNodes filament;
};
Bench filament_under_the_hand() {
  Bench b;
  TensegrityParams p;
  p.n_sections = 4;
  b.filament = add_tensegrity(b.system, p, CentreLine::straight({0, -0.5, -20}, {0, 0, 1}), 0);
  for (std::uint32_t a : b.filament.anchor_sets.front()) b.system.nodes.fixed[a] = 1;
  for (std::uint32_t a : b.filament.anchor_sets.back()) b.system.nodes.fixed[a] = 1;
  return b;
}

TEST(ParticleHand, PushesAFilamentAndIsNeverPushedBack) {
  Bench b = filament_under_the_hand();
  ProceduralSource source(gesture_script("push"));
  // The index tip's touch point comes down to 1 cm below the origin of tracking space, where
  // the filament's top is: 1 diameter into it.
  HandConfig c = config;
  c.origin = {0, 0, 0};
  ParticleHand hand = add_particle_hand(b.system, Hand::right,
                                        source.sample(Hand::right, 0).skeleton, c, 1);
  Environment env;
  env.drag = 0.05;
  Simulation sim(b.system, make_backend("cpu", {1}), env);
  const std::uint32_t middle = b.filament.particles[b.filament.particles.size() / 2];
  const double y0 = sim.state().position[middle].y;
  double lowest = y0;
  for (int frame = 1; frame <= 2 * 90; ++frame) {  // until the hand holds at the bottom
    const TrackedHand next = source.sample(Hand::right, frame / 90.0);
    follow(sim, hand, next.skeleton, c, 50);
    sim.run(50);
    lowest = std::min(lowest, sim.state().position[middle].y);
    const std::vector<Vec3d> want = particle_positions(hand, next.skeleton, c);
    ASSERT_LT(norm(sim.state().position[hand.nodes[0]] - want[0]), 1e-3) << "frame " << frame;
  }
  EXPECT_LT(lowest, y0 - 0.5) << "the filament's middle is pushed down";
  const std::vector<Vec3d> r = sim.fixed_reactions();
  double felt = 0;
  for (const Vec3d& f : r) felt = std::max(felt, norm(f));
  EXPECT_GT(felt, 0) << "the hand feels the filament";
}

TEST(Grab, PinchAndFistAreRecognisedWithHysteresis) {
  const GrabConfig g;
  const HandSkeleton open = procedural_hand(Hand::right, {});
  EXPECT_EQ(classify(open, g, Gesture::open), Gesture::open);
  EXPECT_EQ(classify(procedural_hand(Hand::right, {}, 1.0), g, Gesture::open), Gesture::pinch);
  EXPECT_EQ(classify(procedural_hand(Hand::left, {}, 1.0), g, Gesture::open), Gesture::pinch);
  EXPECT_EQ(classify(procedural_hand(Hand::right, {}, 0, 1.0), g, Gesture::open), Gesture::fist);
  // Find a pinch amount between the close and open thresholds: it keeps what was there.
  double between = -1;
  for (double a = 0; a <= 1; a += 0.01) {
    const HandSkeleton h = procedural_hand(Hand::right, {}, a);
    const double d = norm(h[thumb_tip].position - h[index_tip].position);
    if (d > g.pinch_close_m && d < g.pinch_open_m) between = a;
  }
  ASSERT_GT(between, 0);
  const HandSkeleton half = procedural_hand(Hand::right, {}, between);
  EXPECT_EQ(classify(half, g, Gesture::open), Gesture::open);
  EXPECT_EQ(classify(half, g, Gesture::pinch), Gesture::pinch);
  GrabConfig bad;
  bad.pinch_open_m = 0.01;
  EXPECT_THROW(validate(bad), ParameterError);
}

TEST(Grab, APinchMovesAFilamentEndAndReleasesIt) {
  // A filament along z, clamped at its far end; its free end lies at the pinch point.
  System s;
  TensegrityParams p;
  p.n_sections = 3;
  const double length = tensegrity_length(p);
  const ObjectNodes f = add_tensegrity(s, p, CentreLine::straight({0, 0, -length}, {0, 0, 1}), 0);
  for (std::uint32_t a : f.anchor_sets.front()) s.nodes.fixed[a] = 1;
  ProceduralSource source(gesture_script("pinch"));
  ParticleHand hand = add_particle_hand(s, Hand::right, source.sample(Hand::right, 0).skeleton,
                                        config, 1);
  Environment env;
  env.drag = 0.1;
  Simulation sim(s, make_backend("cpu", {1}), env);
  Grabber grabber;
  const std::uint32_t end = f.particles.back();
  const double y0 = sim.state().position[end].y;
  double highest = y0;
  bool grabbed = false;
  for (int frame = 1; frame <= int(source.duration_s() * 90); ++frame) {
    const HandSkeleton next = source.sample(Hand::right, frame / 90.0).skeleton;
    grabber.update(sim, next, config, GrabConfig{}, {1});
    grabbed = grabbed || !grabber.held().empty();
    if (!grabber.held().empty()) {
      EXPECT_EQ(grabber.gesture(), Gesture::pinch);
      EXPECT_TRUE(std::find(grabber.held().begin(), grabber.held().end(), end) !=
                  grabber.held().end());
    }
    follow(sim, hand, next, config, 40);
    sim.run(40);
    highest = std::max(highest, sim.state().position[end].y);
  }
  EXPECT_TRUE(grabbed);
  EXPECT_TRUE(grabber.held().empty()) << "released at the end";
  EXPECT_GT(highest, y0 + 2.0) << "the lift (5 cm = 5 diameters) raised the end";
  // Released, it relaxes back towards straight.
  sim.run(20000);
  EXPECT_LT(std::abs(sim.state().position[end].y - y0), 0.5 * (highest - y0));
}

TEST(ProceduralSource, RecordsReplayAndLoseTrackingWhereScripted) {
  ProceduralSource push(gesture_script("push"));
  EXPECT_TRUE(push.present(Hand::right));
  EXPECT_FALSE(push.present(Hand::left));
  const TrackedHand before = push.sample(Hand::right, 2.19);
  const TrackedHand during = push.sample(Hand::right, 2.3);
  EXPECT_TRUE(before.tracked);
  EXPECT_FALSE(during.tracked);
  EXPECT_EQ(during.skeleton[index_tip].position, before.skeleton[index_tip].position) << "frozen";
  std::vector<RecordedFrame> frames = record(push, 20);
  EXPECT_EQ(frames.size(), 81u);
  ReplaySource replay(frames);
  EXPECT_NEAR(replay.duration_s(), 4.0, 1e-12);
  const TrackedHand again = replay.sample(Hand::right, 1.0);
  EXPECT_LT(norm(again.skeleton[index_tip].position - ProceduralSource(gesture_script("push"))
                                                          .sample(Hand::right, 1.0)
                                                          .skeleton[index_tip]
                                                          .position),
            1e-12);
  EXPECT_THROW(gesture_script("wave"), ParameterError);
}

// The index fingertip presses a particle held by a trap from above, `depth` into it, and slides
// along z by `slide` metres per frame; the particle's B-factor is `b`. What the index site feels
// after 10 frames.
HapticSiteFrame feel(double depth, double slide, double b) {
  System s;
  const HandSkeleton open = procedural_hand(Hand::right, {0, 0, 0});
  ParticleHand hand = add_particle_hand(s, Hand::right, open, config, 1);
  const std::uint32_t tip = hand.nodes[hand.sites[index_site].back()];
  const Vec3d below = s.nodes.position[tip] - Vec3d{0, s.nodes.radius[tip] + 0.5 - depth, 0};
  const std::uint32_t target = s.nodes.add(NodeKind::particle, below, 0.5, 0);
  Environment env;
  env.drag = 0.2;
  Simulation sim(s, make_backend("cpu", {1}), env);
  sim.add_trap(target, below, 0.2);
  std::vector<double> b_factor(s.nodes.size(), 0.0);
  b_factor[target] = b;
  HapticMapping m;
  m.five_levels = false;
  m.speed_full = 0.01;
  m.force_full = 0.05;
  HandHaptics haptics(sim, hand, {0x10, 0x11, 0x12, 0x13, 0x14, 0x15}, m);
  HapticSiteFrame out;
  const std::uint64_t cycles = 20;
  for (int frame = 1; frame <= 10; ++frame) {
    const HandSkeleton next = procedural_hand(Hand::right, {0, 0, slide * frame});
    follow(sim, hand, next, config, cycles);
    sim.run(cycles);
    NodeState st;
    const auto state = [&]() -> const NodeState& { return st = sim.state(); };
    out = haptics.frame(sim, hand, sim.fixed_reactions(), state, b_factor, cycles,
                        frame / 90.0)[index_site];
  }
  if (out.contact.touching) {
    EXPECT_EQ(out.touched, target);
  }
  return out;
}

TEST(PointerSource, TheMouseHandTouchesWhereThePointerIsAndPinchesOnTheButton) {
  PointerSource mouse;
  mouse.set({0.1, 0.2, 0.3}, false);
  TrackedHand h = mouse.sample(Hand::right, 0);
  EXPECT_TRUE(h.tracked);
  EXPECT_LT(norm(h.skeleton[index_tip].position - Vec3d{0.1, 0.2 + 0.007, 0.3}), 1e-12);
  EXPECT_EQ(classify(h.skeleton, GrabConfig{}, Gesture::open), Gesture::open);
  mouse.set({0.1, 0.2, 0.3}, true);
  h = mouse.sample(Hand::right, 0);
  EXPECT_EQ(classify(h.skeleton, GrabConfig{}, Gesture::open), Gesture::pinch);
  EXPECT_LT(norm(grab_point(h.skeleton, Gesture::pinch) - Vec3d{0.1, 0.2, 0.3}), 1e-12);
  EXPECT_FALSE(mouse.sample(Hand::left, 0).tracked);
}

TEST(HandHaptics, HarderPressFasterSlideAndHigherBAreFelt) {
  const HapticSiteFrame light = feel(0.1, 0, 40), hard = feel(0.3, 0, 40);
  ASSERT_TRUE(light.contact.touching);
  EXPECT_GT(hard.contact.force, 1.5 * light.contact.force);
  EXPECT_GT(hard.command.pressure, light.command.pressure);
  const HapticSiteFrame slow = feel(0.2, 0.0001, 40), fast = feel(0.2, 0.0004, 40);
  // 0.0001 m per frame of 20 cycles at scale 100 is 5e-4 per cycle, 0.0004 m is 2e-3.
  EXPECT_NEAR(slow.contact.sliding_speed, 5e-4, 2e-4);
  EXPECT_NEAR(fast.contact.sliding_speed, 2e-3, 5e-4);
  EXPECT_GT(fast.command.frequency, slow.command.frequency);
  const HapticSiteFrame low_b = feel(0.2, 0, 15), high_b = feel(0.2, 0, 70);
  EXPECT_EQ(low_b.contact.b_factor, 15);
  EXPECT_GT(high_b.command.amplitude, low_b.command.amplitude);
  const HapticSiteFrame none = feel(-0.5, 0, 40);  // half a diameter above: no touch
  EXPECT_FALSE(none.contact.touching);
  EXPECT_EQ(none.command.pressure, 0);
}

}  // namespace
}  // namespace tsg::test
