// Closed-form answers for the thesis's update (Eq. 4-5), one test body per backend.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "backends/backend_cases.h"
#include "core/error.h"
#include "core/physics.h"
#include "core/simulation.h"

namespace tsg::test {
namespace {

class ClosedForm : public testing::TestWithParam<BackendCase> {
 protected:
  void SetUp() override { TSG_SKIP_IF_UNAVAILABLE(GetParam()); }
  double eps() const { return GetParam().make()->epsilon(); }
  Simulation simulate(System s, Environment env) {
    return Simulation(std::move(s), GetParam().make(), env);
  }
};

// Two nodes joined by a spring of constant k at each end, stretched by U and released.
// The relative coordinate u = |x2 - x1| - rest obeys w' = a (w - K u), u' = u + w' with
// K = 2k and a = 1 - drag, whose solution is u_n = rho^n (A cos n theta + B sin n theta) with
// rho = sqrt(a), cos theta = (1 + a - a K) / (2 sqrt(a)), A = U, B from u_1 = U (1 - a K).
TEST_P(ClosedForm, SpringOscillationPeriodAndDecay) {
  for (double drag : {0.0, 0.02}) {
    const double k = 0.05, rest = 2.0, stretch = 0.3;
    System s;
    s.nodes.add(NodeKind::particle, {-0.5 * (rest + stretch), 0, 0}, 0.5);
    s.nodes.add(NodeKind::particle, {0.5 * (rest + stretch), 0, 0}, 0.5);
    s.springs.push_back({0, 1, rest, k, k, SpringRole::generic, SpringRole::generic});
    Environment env;
    env.drag = drag;
    Simulation sim = simulate(s, env);
    const double a = 1 - drag, K = 2 * k;
    const double rho = std::sqrt(a), theta = std::acos((1 + a - a * K) / (2 * rho));
    const double A = stretch,
                 B = (stretch * (1 - a * K) / rho - A * std::cos(theta)) / std::sin(theta);
    const int cycles = 300;  // about 15 periods of 2 pi / theta = 19.8 cycles
    double worst = 0, previous = stretch;
    std::vector<double> crossings;  // the times where u changes sign, interpolated linearly
    for (int n = 1; n <= cycles; ++n) {
      sim.run(1);
      const NodeState st = sim.state();
      const double u = st.position[1].x - st.position[0].x - rest;
      const double expected = std::pow(rho, n) *
                              (A * std::cos(n * theta) + B * std::sin(n * theta));
      worst = std::max(worst, std::abs(u - expected));
      if ((previous > 0) != (u > 0)) crossings.push_back(n - 1 + previous / (previous - u));
      previous = u;
    }
    // Rounding of positions of size ~1 by a few ulps per cycle, accumulated at most linearly
    // (the oscillator is stable): 8 eps per cycle.
    EXPECT_LT(worst, 8 * eps() * cycles) << "drag " << drag;
    // The period measured from the sign changes of u, two per period. Linear interpolation
    // between cycles places a zero of a sampled sine within theta^2 / 60 < 0.002 cycles, so
    // the period from the first to the last of the crossings is within 1e-3 cycles.
    ASSERT_GE(crossings.size(), 20u) << "drag " << drag;
    const double period = 2 * (crossings.back() - crossings.front()) / (crossings.size() - 1);
    EXPECT_NEAR(period, 2 * std::numbers::pi / theta, 1e-3) << "drag " << drag;
    // And the continuous limit: the period is close to 2 pi / sqrt(2k) for a soft spring.
    EXPECT_NEAR(period, 2 * std::numbers::pi / std::sqrt(K), 0.5) << "drag " << drag;
  }
}

// A constant force F with drag d: v -> v_inf = F (1 - d) / d, the fixed point of v = a (v + F).
TEST_P(ClosedForm, TerminalVelocityUnderConstantForce) {
  System s;
  s.nodes.add(NodeKind::particle, {0, 0, 0}, 0.5);
  Environment env;
  env.drag = 0.05;
  Simulation sim = simulate(s, env);
  const Vec3d force{0.01, -0.002, 0.004};
  sim.set_force(0, force);
  sim.run(1000);  // a^1000 = 5e-23: the transient is gone
  const Vec3d v = sim.state().velocity[0];
  const Vec3d expected = force * ((1 - env.drag) / env.drag);
  // Each cycle rounds v by ~2 ulp; the error decays by a per cycle, so it stays below
  // 2 ulp / (1 - a) = 40 ulp: 64 eps relative.
  EXPECT_LT(norm(v - expected), 64 * eps() * norm(expected));
  // Gravity is the same kind of term.
  env.gravity = {0, 0, -0.001};
  sim.clear_forces();
  sim.set_environment(env);
  sim.run(1000);
  EXPECT_NEAR(sim.state().velocity[0].z, -0.001 * 0.95 / 0.05, 64 * eps() * 0.019);
}

// Two overlapping particles at rest separate symmetrically (equal and opposite forces) and
// leave with no more kinetic energy than the contact energy they had, within the
// discretisation error of the first-order update: without drag and with a contact resolved in
// ~10 cycles (strength 0.02) that error is <= 3.3 % for overlaps up to 0.1 (measured), and
// halving the strength halves it. With the default drag they always leave with less.
double separation_energy_ratio(const BackendCase& backend, double overlap, double strength,
                               double drag) {
  System s;
  const double r = 1.0 - overlap;
  s.nodes.add(NodeKind::particle, {-0.5 * r, 0.25, 1.0}, 0.5);
  s.nodes.add(NodeKind::particle, {0.5 * r, 0.25, 1.0}, 0.5);
  Environment env;
  env.drag = drag;
  env.collision_strength = strength;
  env.contact_force_cap = 10;  // not acting here
  Simulation sim(s, backend.make(), env);
  NodeState st;
  for (int n = 0; n < 200; ++n) {
    sim.run(1);
    st = sim.state();
    EXPECT_EQ(st.position[0].x, -st.position[1].x) << "symmetric separation, cycle " << n;
    EXPECT_EQ(st.velocity[0].x, -st.velocity[1].x) << "equal and opposite, cycle " << n;
  }
  EXPECT_GT(st.position[1].x - st.position[0].x, 1.0) << "separated";
  EXPECT_EQ(st.position[0].y, 0.25);
  EXPECT_EQ(st.velocity[0].z, 0.0);
  const double ke = 0.5 *
                    (dot(st.velocity[0], st.velocity[0]) + dot(st.velocity[1], st.velocity[1]));
  return ke / contact_energy(r, 1.0, strength);
}

TEST_P(ClosedForm, OverlappingParticlesSeparateSymmetricallyWithoutGainingEnergy) {
  for (double overlap : {0.02, 0.05, 0.1}) {
    const double coarse = separation_energy_ratio(GetParam(), overlap, 0.02, 0.0);
    const double fine = separation_energy_ratio(GetParam(), overlap, 0.01, 0.0);
    EXPECT_GT(coarse, 0.99) << "overlap " << overlap;
    EXPECT_LT(coarse, 1.04) << "overlap " << overlap;
    EXPECT_LT(std::abs(fine - 1), 0.7 * std::abs(coarse - 1)) << "first-order convergence";
    const Environment defaults;
    EXPECT_LT(
        separation_energy_ratio(GetParam(), overlap, defaults.collision_strength, defaults.drag),
        1.0)
        << "with the default drag and strength, overlap " << overlap;
  }
}

// A deep overlap is capped: the particles cannot be launched faster than the cap allows.
TEST_P(ClosedForm, DeepOverlapIsCappedAndCounted) {
  System s;
  s.nodes.add(NodeKind::particle, {0, 0, 0}, 0.5);
  s.nodes.add(NodeKind::particle, {0.05, 0, 0}, 0.5);
  s.nodes.add(NodeKind::particle, {5, 5, 5}, 0.5);
  s.nodes.add(NodeKind::particle, {5, 5, 5}, 0.5);  // exactly coincident
  Environment env;
  env.drag = 0.1;
  env.contact_force_cap = 0.05;
  Simulation sim = simulate(s, env);
  const RunReport r = sim.run(1);
  EXPECT_EQ(r.contacts, 2u);
  EXPECT_EQ(r.capped_contacts, 2u);
  const NodeState st = sim.state();
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(norm(st.velocity[i]), 0.05 * 0.9, 1e-6 * 0.045) << "node " << i;
  EXPECT_LT(st.velocity[2].x, 0) << "coincident: the lower index goes to -x";
  EXPECT_GT(st.velocity[3].x, 0);
}

// Stationary <v^2> per component equals kT for the damped update, at low and high drag (the
// continuous-time variance 2 d kT would miss by 12 % at d = 0.05 and by a factor 3 at d = 0.5).
// Sample: 512 free nodes (half particles of radius 0, half anchors) x 3 components x 236
// snapshots 50 cycles apart (correlation a^50 <= 0.08) = 362 496 values; the standard error of
// the mean of v^2 is then sqrt(2 / 362496) = 0.23 %, so the 3 % tolerance is 13 standard errors.
TEST_P(ClosedForm, EquipartitionUnderBrownianForces) {
  for (double drag : {0.05, 0.5}) {
    System s;
    for (int i = 0; i < 512; ++i)
      s.nodes.add(i % 2 ? NodeKind::anchor : NodeKind::particle,
                  {double(i % 8), double(i / 8 % 8), double(i / 64)}, 0.0);
    Environment env;
    env.drag = drag;
    env.temperature = 2e-4;
    env.seed = 11;
    Simulation sim = simulate(s, env);
    sim.run(200);
    double sum = 0;
    std::size_t samples = 0;
    for (int snap = 0; snap < 236; ++snap) {
      sim.run(50);
      for (const Vec3d& v : sim.state().velocity) {
        sum += dot(v, v);
        samples += 3;
      }
    }
    EXPECT_NEAR(sum / double(samples), env.temperature, 0.03 * env.temperature) << "drag " << drag;
  }
}

// A clamped node (fixed, at rest) is not integrated: neither springs, forces, traps, gravity
// nor Brownian motion move it.
TEST_P(ClosedForm, FixedNodeNeverMoves) {
  System s;
  for (int i = 0; i < 10; ++i)
    s.nodes.add(NodeKind::particle, {i * 0.9, 0.5, -2.0}, 0.5, 0, i == 0);
  for (std::uint32_t i = 1; i < 10; ++i) s.add_spring(i - 1, i, 0.1);
  Environment env;
  env.temperature = 1e-3;
  env.gravity = {0, -0.001, 0};
  Simulation sim = simulate(s, env);
  sim.set_force(0, {0.1, 0.1, 0.1});
  sim.set_force(9, {0, 0.01, 0});
  sim.add_trap(0, {5, 5, 5}, 0.5);
  const Vec3d x0 = s.nodes.position[0];
  for (int n = 0; n < 20; ++n) {
    sim.run(10);
    const NodeState st = sim.state();
    ASSERT_EQ(st.position[0], x0);
    ASSERT_EQ(st.velocity[0], Vec3d{});
  }
  EXPECT_GT(norm(sim.state().position[9] - s.nodes.position[9]), 0.1) << "the rest moves";
}

// A fixed node is kinematic: it moves by the velocity it was given, exactly, whatever pulls on
// it, and a new move places it and changes its velocity between two cycles.
TEST_P(ClosedForm, KinematicNodeFollowsItsVelocityExactly) {
  System s;
  s.nodes.add(NodeKind::particle, {0, 0, 0}, 0.5, 0, true);
  s.nodes.add(NodeKind::particle, {0.9, 0, 0}, 0.5);
  s.add_spring(0, 1, 0.1);
  s.nodes.velocity[0] = {0.01, 0, 0};
  Environment env;
  env.temperature = 1e-3;
  Simulation sim = simulate(s, env);
  sim.add_trap(0, {5, 5, 5}, 0.5);
  sim.run(50);
  // 50 additions of 0.01: a few ulps of 0.5.
  EXPECT_NEAR(sim.state().position[0].x, 0.5, 8 * eps());
  EXPECT_EQ(sim.state().position[0].y, 0.0);
  sim.move_fixed({{0, {1, 2, 3}, {0, -0.02, 0}}});
  sim.run(10);
  const NodeState st = sim.state();
  EXPECT_NEAR(st.position[0].x, 1.0, 4 * eps());
  EXPECT_NEAR(st.position[0].y, 2.0 - 0.2, 8 * eps());
  EXPECT_NEAR(st.velocity[0].y, -0.02, 4 * eps());
  EXPECT_GT(st.position[1].y, 0.05) << "the free node is dragged along by the spring";
  EXPECT_THROW(sim.move_fixed({{1, {0, 0, 0}, {0, 0, 0}}}), ParameterError);
}

// Reactions. Two fixed nodes joined by a stretched spring feel a constant force, so the
// reaction summed over n cycles is n times the closed form. A fixed particle overlapping a
// free one feels the contact force of the first cycle exactly, tripled by a contact scale of 3
// on either of them; two overlapping fixed particles do not touch at all.
TEST_P(ClosedForm, FixedReactionsAndContactScale) {
  const double gap = 0.8, rest = 0.5, k = 0.02, strength = 0.1, cap = 10;
  for (double scale : {1.0, 3.0}) {
    System s;
    s.nodes.add(NodeKind::particle, {0, 0, 0}, 0.5, 0, true);
    s.nodes.add(NodeKind::particle, {gap, 0, 0}, 0.5, 0, true);  // overlaps 0: no contact
    s.nodes.add(NodeKind::particle, {0, gap, 0}, 0.5);           // overlaps 0: contact
    s.nodes.contact_scale[scale > 2 ? 2 : 0] = scale;
    s.springs.push_back({0, 1, rest, k, k, SpringRole::generic, SpringRole::generic});
    Environment env;
    env.collision_strength = strength;
    env.contact_force_cap = cap;
    Simulation sim = simulate(s, env);
    sim.run(1);
    ASSERT_EQ(sim.fixed_nodes(), (std::vector<std::uint32_t>{0, 1}));
    std::vector<Vec3d> r = sim.fixed_reactions();
    ASSERT_EQ(r.size(), 2u);
    // The contact law F = strength R (R/r)^7 ((R/r)^6 - 1) / 6 at R = 1, r = gap = 4/5, by
    // hand: 5^7 (5^6 - 4^6) / (4^13 * 6) = 900703125 / 402653184 (well below the cap).
    const double push = strength * scale * 900703125.0 / 402653184.0;
    const double pull = k * (gap - rest);
    // Node 0: pulled towards +x by the spring, pushed towards -y by node 2.
    EXPECT_NEAR(r[0].x, pull, 8 * eps() * pull) << "scale " << scale;
    EXPECT_NEAR(r[0].y, -push, 8 * eps() * push) << "scale " << scale;
    EXPECT_NEAR(r[1].x, -pull, 8 * eps() * pull);
    EXPECT_EQ(r[1].y, 0.0) << "fixed particles do not touch";
    const int n = 40;
    sim.run(n);
    r = sim.fixed_reactions();
    EXPECT_NEAR(r[1].x, -n * pull, 8 * eps() * n * pull) << "each run sums its own cycles";
  }
}

// Live tuning: changing one object's constants of one role acts from the next cycle, on that
// object only, and leaves the state where it was.
TEST_P(ClosedForm, SpringConstantsChangeBetweenCyclesForOneObjectAndRole) {
  System s;
  for (std::uint32_t object : {0u, 1u}) {
    const double y = 3.0 * object;
    const std::uint32_t a = s.nodes.add(NodeKind::anchor, {0, y, 0}, 0, object, true);
    const std::uint32_t b = s.nodes.add(NodeKind::anchor, {1, y, 0}, 0, object, true);
    s.springs.push_back(
        {a, b, 0.5, 0.1, 0.1, SpringRole::anchor_anchor, SpringRole::anchor_anchor});
  }
  Simulation sim = simulate(s, Environment{});
  sim.run(1);
  EXPECT_NEAR(sim.fixed_reactions()[0].x, 0.1 * 0.5, 8 * eps());
  EXPECT_EQ(sim.set_spring_constants(1, SpringRole::anchor_anchor, 0.4), 2u);
  EXPECT_EQ(sim.set_spring_constants(1, SpringRole::anchor_particle, 0.4), 0u);
  sim.run(1);
  const std::vector<Vec3d> r = sim.fixed_reactions();
  EXPECT_NEAR(r[0].x, 0.1 * 0.5, 8 * eps()) << "object 0 unchanged";
  EXPECT_NEAR(r[2].x, 0.4 * 0.5, 8 * eps()) << "object 1 stiffer";
  EXPECT_NEAR(r[3].x, -0.4 * 0.5, 8 * eps());
  EXPECT_THROW(sim.set_spring_constants(0, SpringRole::anchor_anchor, -1), ParameterError);
  // Both objects and two roles in one pass (only anchor_anchor ends exist here).
  EXPECT_EQ(sim.set_spring_constants({0, 1}, {SpringRole::anchor_anchor, SpringRole::bridge}, 0.2),
            4u);
  sim.run(1);
  for (const Vec3d& f : sim.fixed_reactions()) EXPECT_NEAR(std::abs(f.x), 0.2 * 0.5, 8 * eps());
}

// Anchors never collide.
TEST_P(ClosedForm, AnchorsNeverCollide) {
  System s;
  s.nodes.add(NodeKind::anchor, {0, 0, 0}, 0.5);
  s.nodes.add(NodeKind::particle, {0.5, 0, 0}, 0.5);
  s.nodes.add(NodeKind::anchor, {0.2, 0, 0}, 0.5);
  Simulation sim = simulate(s, {});
  EXPECT_EQ(sim.run(5).contacts, 0u);
  for (const Vec3d& v : sim.state().velocity) EXPECT_EQ(v, Vec3d{});
}

// A run that blows up stops and names the first bad node and the cycle.
TEST_P(ClosedForm, NonFiniteStateStopsTheRunNamingNodeAndCycle) {
  System s;
  for (int i = 0; i < 4; ++i) s.nodes.add(NodeKind::particle, {i * 3.0, 0, 0}, 0.5);
  Simulation sim = simulate(s, {});
  sim.run(7);
  sim.set_force(2, {1e308, 0, 0});  // finite, but the velocity overflows to inf
  try {
    sim.run(100);
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_EQ(e.node, 2u);
    EXPECT_GE(e.cycle, 7u);
    EXPECT_LT(e.cycle, 107u);
    EXPECT_EQ(sim.cycle(), e.cycle + 1) << "the run stopped after the bad cycle";
    EXPECT_NE(std::string(e.what()).find("node 2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cycle " + std::to_string(e.cycle)), std::string::npos);
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, ClosedForm, testing::ValuesIn(all_backends()), case_name);

}  // namespace
}  // namespace tsg::test
