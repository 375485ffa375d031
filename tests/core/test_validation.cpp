// Invalid parameters are refused with a message naming them.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "backends/registry.h"
#include "core/error.h"
#include "core/simulation.h"

namespace tsg {
namespace {

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const ParameterError& e) {
    return e.what();
  }
  return "(no error)";
}

bool mentions(const std::string& message, const std::string& part) {
  return message.find(part) != std::string::npos;
}

System two_nodes() {
  System s;
  s.nodes.add(NodeKind::particle, {0, 0, 0}, 0.5);
  s.nodes.add(NodeKind::anchor, {1, 0, 0}, 0.5);
  s.add_spring(0, 1, 0.1);
  return s;
}

TEST(Validation, EnvironmentNamesTheBadParameter) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto env_error = [](auto change) {
    Environment e;
    change(e);
    return error_of([&] { validate(e); });
  };
  EXPECT_TRUE(mentions(env_error([](Environment& e) { e.drag = 1.0; }), "drag must be in [0, 1)"));
  EXPECT_TRUE(mentions(env_error([](Environment& e) { e.drag = -0.1; }), "drag"));
  EXPECT_TRUE(mentions(env_error([&](Environment& e) { e.drag = nan; }), "drag"));
  EXPECT_TRUE(mentions(env_error([&](Environment& e) { e.gravity.y = nan; }), "gravity must be"));
  EXPECT_TRUE(
      mentions(env_error([](Environment& e) { e.collision_strength = -1; }), "collision_strength"));
  EXPECT_TRUE(
      mentions(env_error([](Environment& e) { e.contact_force_cap = 0; }), "contact_force_cap"));
  EXPECT_TRUE(mentions(env_error([](Environment& e) { e.temperature = -1; }), "temperature"));
  EXPECT_TRUE(mentions(env_error([](Environment& e) {
                         e.temperature = 1e-3;
                         e.drag = 0;
                       }),
                       "drag"));
  EXPECT_EQ(env_error([](Environment&) {}), "(no error)");
}

TEST(Validation, SystemNamesTheBadNodeOrSpring) {
  auto sys_error = [](auto change) {
    System s = two_nodes();
    change(s);
    return error_of([&] { validate(s); });
  };
  EXPECT_TRUE(mentions(sys_error([](System& s) { s.nodes.radius[1] = -0.5; }), "node 1: radius"));
  EXPECT_TRUE(
      mentions(sys_error([](System& s) { s.nodes.position[0].z = NAN; }), "node 0: position"));
  EXPECT_TRUE(
      mentions(sys_error([](System& s) { s.nodes.velocity[1].x = INFINITY; }), "node 1: velocity"));
  EXPECT_TRUE(mentions(sys_error([](System& s) { s.springs[0].b = 7; }), "spring 0 (0-7)"));
  EXPECT_TRUE(mentions(sys_error([](System& s) { s.springs[0].b = 0; }), "itself"));
  EXPECT_TRUE(mentions(sys_error([](System& s) { s.springs[0].rest = -1; }), "rest length"));
  EXPECT_TRUE(mentions(sys_error([](System& s) { s.springs[0].k_b = NAN; }), "constants"));
  EXPECT_TRUE(mentions(sys_error([](System& s) { s.nodes.fixed.pop_back(); }), "lengths"));
}

TEST(Validation, SimulationRefusesBadInputAndKeepsItsState) {
  Simulation sim(two_nodes(), make_backend("cpu"));
  Environment bad;
  bad.drag = 1.5;
  EXPECT_TRUE(mentions(error_of([&] { sim.set_environment(bad); }), "drag"));
  EXPECT_EQ(sim.environment().drag, Environment{}.drag) << "the old environment stays";
  EXPECT_TRUE(mentions(error_of([&] { sim.set_force(5, {1, 0, 0}); }), "node 5"));
  EXPECT_TRUE(mentions(error_of([&] { sim.set_force(0, {NAN, 0, 0}); }), "finite"));
  EXPECT_TRUE(mentions(error_of([&] { sim.add_trap(0, {0, 0, 0}, -1); }), "stiffness"));
  EXPECT_TRUE(mentions(error_of([&] { sim.move_trap(3, {0, 0, 0}); }), "trap 3"));
  const std::size_t t = sim.add_trap(0, {0, 0, 0}, 0.1);
  sim.remove_trap(t);
  EXPECT_TRUE(mentions(error_of([&] { sim.move_trap(t, {0, 0, 0}); }), "does not exist"));
  EXPECT_TRUE(mentions(error_of([] { make_backend("gpu9000"); }), "unknown backend 'gpu9000'"));
  System bad_system = two_nodes();
  bad_system.nodes.radius[0] = -1;
  EXPECT_TRUE(mentions(error_of([&] { Simulation(bad_system, make_backend("cpu")); }), "radius"));
}

}  // namespace
}  // namespace tsg
