// A simulation given a system that outlives it (a scene's) reads it in place, and copies it
// only when a spring changes, so that the caller's system stays as built.
#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "backends/registry.h"
#include "core/simulation.h"
#include "core/units.h"

namespace tsg {
namespace {

System fixed_pair() {
  System s;
  const std::uint32_t a = s.nodes.add(NodeKind::anchor, {0, 0, 0}, 0, 0, true);
  const std::uint32_t b = s.nodes.add(NodeKind::anchor, {1, 0, 0}, 0, 0, true);
  s.springs.push_back({a, b, 0.5, 0.1, 0.1, SpringRole::anchor_anchor, SpringRole::anchor_anchor});
  return s;
}

TEST(Simulation, ABorrowedSystemIsReadInPlaceUntilASpringChanges) {
  const System built = fixed_pair();
  Simulation sim(std::cref(built), make_backend("reference"));
  EXPECT_EQ(&sim.system(), &built) << "not copied";
  sim.run(1);
  EXPECT_DOUBLE_EQ(sim.fixed_reactions()[0].x, 0.1 * 0.5);

  EXPECT_EQ(sim.set_spring_constants(1, SpringRole::anchor_anchor, 0.4), 0u) << "no object 1";
  EXPECT_EQ(&sim.system(), &built) << "nothing changed: still not copied";

  sim.set_rest_lengths(0, {0.25});
  EXPECT_NE(&sim.system(), &built);
  EXPECT_EQ(sim.system().springs[0].rest, 0.25);
  EXPECT_EQ(built.springs[0].rest, 0.5) << "the caller's system stays as built";
  EXPECT_EQ(sim.set_spring_constants(0, SpringRole::anchor_anchor, 0.4), 2u);
  EXPECT_EQ(sim.system().springs[0].k_a, 0.4);
  EXPECT_EQ(built.springs[0].k_a, 0.1);
  sim.run(1);
  EXPECT_DOUBLE_EQ(sim.fixed_reactions()[0].x, 0.4 * 0.75) << "the backend has the changes";
}

TEST(Simulation, AGivenSystemIsItsOwn) {
  System given = fixed_pair();
  const Spring* springs = given.springs.data();
  Simulation sim(std::move(given), make_backend("reference"));
  EXPECT_EQ(sim.system().springs.data(), springs) << "moved in, not copied";
  sim.set_rest_lengths(0, {0.25});
  EXPECT_EQ(sim.system().springs.data(), springs) << "changed in place";
  EXPECT_EQ(sim.system().springs[0].rest, 0.25);
}

// The reference backend, counting the calls of load_step.
class CountingSteps final : public Backend {
 public:
  explicit CountingSteps(int& calls) : inner_(make_backend("reference")), calls_(calls) {}
  std::string name() const override { return inner_->name(); }
  double epsilon() const override { return inner_->epsilon(); }
  void load(const System& s) override { inner_->load(s); }
  void set_external(const ExternalForces& e) override { inner_->set_external(e); }
  NodeState state() const override { return inner_->state(); }
  void move_fixed(const std::vector<KinematicMove>& m) override { inner_->move_fixed(m); }
  std::vector<Vec3d> fixed_reactions() const override { return inner_->fixed_reactions(); }
  void update_springs(const std::vector<Spring>& s) override { inner_->update_springs(s); }
  void load_step(const System& s) override {
    ++calls_;
    inner_->load_step(s);
  }
  RunStatus run(const Environment& env, std::uint64_t first, std::uint64_t cycles) override {
    return inner_->run(env, first, cycles);
  }

 private:
  std::unique_ptr<Backend> inner_;
  int& calls_;
};

// A simulation of the thesis's dynamics never has its backend take the overdamped step's copy
// of the springs (Backend::load_step); the first overdamped run does, once.
TEST(Simulation, TheOverdampedStepIsTakenAtTheFirstOverdampedRunOnly) {
  System s = fixed_pair();
  s.units = microtubule_units();
  s.nodes.add(NodeKind::particle, {3, 0, 0}, 0.5);  // a free bead, with its drag
  int calls = 0;
  Simulation sim(s, std::make_unique<CountingSteps>(calls));
  sim.run(10);
  EXPECT_EQ(calls, 0);
  Environment overdamped;
  overdamped.dynamics = "overdamped";
  sim.set_environment(overdamped);
  sim.run(2);
  sim.run(2);
  EXPECT_EQ(calls, 1);
  sim.set_environment(Environment{});
  sim.run(2);
  sim.set_environment(overdamped);
  sim.run(2);
  EXPECT_EQ(calls, 1) << "the step follows the springs from then on (update_springs)";
}

}  // namespace
}  // namespace tsg
