// A simulation given a system that outlives it (a scene's) reads it in place, and copies it
// only when a spring changes, so that the caller's system stays as built.
#include <gtest/gtest.h>

#include <functional>

#include "backends/registry.h"
#include "core/simulation.h"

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

}  // namespace
}  // namespace tsg
