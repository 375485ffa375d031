// The overdamped dynamics (docs/model.md) against closed forms and polymer physics, one test
// body per backend that runs it (the cuda backend's sparse solves do not exist yet: it refuses
// with a message, checked once), the double-precision backends step by step against the
// reference, and the step's components solved apart as together.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "backends/backend_cases.h"
#include "backends/overdamped.h"
#include "backends/overdamped_scene.h"
#include "core/error.h"
#include "core/simulation.h"
#include "measure/bend.h"
#include "measure/calibrate.h"
#include "measure/thermal.h"

namespace tsg::test {
namespace {

class Overdamped : public testing::TestWithParam<BackendCase> {
 protected:
  void SetUp() override {
    TSG_SKIP_IF_UNAVAILABLE(GetParam());
    if (GetParam().label == "cuda") GTEST_SKIP() << "the overdamped step runs on the host";
  }
  Simulation simulate(System s, Environment env) {
    return Simulation(std::move(s), GetParam().make(), env);
  }
  // The statistical tests run on the reference and cpu backends: the others compute the same
  // step (the solver is shared) and would only repeat them.
  bool statistical() const { return GetParam().label == "reference" || GetParam().label == "cpu"; }
};

TensegrityParams filament(std::uint32_t sections, std::uint32_t section_length) {
  TensegrityParams p;
  p.n_sections = sections;
  p.section_length = section_length;
  return p;
}

// A free sphere diffuses with D = kT / (6 pi eta a) (Stokes-Einstein). 1000 beads far apart,
// 50 steps: 150,000 squared displacements per component, whose mean has a relative standard
// deviation of sqrt(2 / 150000) = 0.37 %; the 2 % is 5.4 of those.
TEST_P(Overdamped, AFreeBeadDiffusesWithStokesEinstein) {
  const Diffusion d = bead_diffusion(GetParam().make, liquid(1e-3, 300), 1000, 50, 1e-6);
  EXPECT_EQ(d.samples, 150000u);
  EXPECT_NEAR(d.measured_m2_per_s / d.expected_m2_per_s, 1.0, 0.02);
}

// The fixed point of the step is force balance, whatever the implicitness: a cantilever pushed
// at its end settles where the static solve of measure/linear.h puts it (the thesis's
// dynamics' static bend, tests/measure). Both solve the same linear problem at small
// deflection (1 % of L), so they agree to the geometric nonlinearity left at that deflection,
// well below 1e-3 of y(L). Its k_pa is the thesis's (per set): no energy, the step's LU path.
TEST_P(Overdamped, ACantileverSettlesAtTheStaticSolve) {
  Cantilever c = make_small_deflection_cantilever(filament(3, 5), 1);
  c.system.units = microtubule_units();
  const double expected = bend_static(c).deflection_end;
  const double tau1 = clamped_filament(filament(3, 5), liquid(1e-3, 0)).tau1_s;
  for (double theta : {1.0, 0.6}) {
    Environment env = liquid(1e-3, 0, theta);
    env.time_step = tau1 / 10;
    Simulation sim = simulate(c.system, env);
    sim.set_force(c.object.particles.back(), {0, c.push, 0});
    sim.run(2000);  // 200 tau_1
    const double y = sim.state().position[c.object.particles.back()].y;
    EXPECT_NEAR(y / expected, 1.0, 1e-3) << "theta " << theta;
  }
}

// The overdamped step takes its springs at the first overdamped run (Backend::load_step), not
// at load: a rest length changed before it, after a cycle of the thesis's dynamics, is the one
// the beads relax to. Two beads 1.5 diameters apart on a spring of rest 1.5, changed to 2.0;
// fully implicit (theta = 1) with steps of a second, thousands of relaxation times, each step
// is a Newton step of the force balance, so 20 steps leave the distance at rounding: 16 ulps
// of the positions (2 diameters; float positions where the backend keeps floats). With the
// springs taken at load the beads would stay 1.5 apart.
TEST_P(Overdamped, TheSpringsAtTheFirstOverdampedRunAreTheOnesItSteps) {
  System s;
  s.units = microtubule_units();
  s.nodes.add(NodeKind::particle, {0, 0, 0}, 0.5);
  s.nodes.add(NodeKind::particle, {1.5, 0, 0}, 0.5);
  s.add_spring(0, 1, 0.1);
  Simulation sim = simulate(s, Environment{});
  sim.run(1);
  sim.set_rest_lengths(0, {2.0});
  Environment env = liquid(1e-3, 0, 1.0);
  env.time_step = 1.0;
  sim.set_environment(env);
  sim.run(20);
  const NodeState st = sim.state();
  const double eps = sim.backend().epsilon();
  EXPECT_NEAR(norm(st.position[1] - st.position[0]), 2.0, 16 * eps * 2.0);
}

// Equipartition for a linear network of forces with an energy (one k_pa for every set): the end
// of a clamped filament fluctuates with <y^2> = kT x its compliance = L^3 kT / (3 EI) in each
// transverse direction. kT is set so that the end's rms deflection is 0.5 % of L (the linear
// regime); dt = tau_1 / 4 with theta = 1/2. Measured with 100,000 steps, <y^2> is 3.7 % low at
// this step (docs/model.md: 3.9 % at tau_1 / 10, 7.5 % at tau_1; +-1.4 %). Here 30,000 steps
// of correlation exp(-1/4) give about 3,700 independent samples per direction, a relative
// standard deviation of the mean square of 1.6 % in the two directions together; this seed
// gives 0.978. The 5 % is about the bias plus one of those: a test at its limit.
TEST_P(Overdamped, AClampedEndFluctuatesAsEquipartitionSays) {
  if (!statistical()) GTEST_SKIP() << "statistical: the reference and cpu backends run it";
  const EndFluctuation f = end_fluctuation(GetParam().make, filament(3, 5), liquid(1e-3, 0), 30000,
                                           4, 0.005);
  EXPECT_NEAR(f.measured_m2 / f.expected_m2, 1.0, 0.05) << "tau_1 " << f.filament.tau1_s << " s";
}

// A clamped filament bent by a load on its end and released relaxes in its first mode with
// tau_1 = zeta L^4 / (EI beta_1^4). The static shape under an end load is 97 % the first mode;
// the higher ones (tau_2 = tau_1 / 40) are gone after one tau_1. The decay time is fitted to
// ln y(L) over [tau_1, 3 tau_1], with dt = tau_1 / 100 and theta = 1/2 (second order: its
// error in tau is (dt/tau)^2 / 12, 1e-5). The filament is not quite an Euler-Bernoulli beam:
// measured, tau / tau_1 is 1.068, 1.045, 1.034, 1.025 at 4, 6, 8, 12 sections of 10 (the
// springs' own compliance, which falls off as 1/L): 8 sections, within the 5 %.
TEST_P(Overdamped, AReleasedCantileverRelaxesWithTheFirstModeTime) {
  const Relaxation r = released_cantilever(GetParam().make, filament(8, 10), liquid(1e-3, 0));
  EXPECT_NEAR(r.measured_tau_s / r.filament.tau1_s, 1.0, 0.05)
      << "tau_1 " << r.filament.tau1_s << " s";
}

// The real microtubule (24 nm, EI = 2.2e-23 N m^2, 300 K, water), calibrated without the
// thesis update's stability limit at the default anchor distance (2 diameters from the axis),
// 2 sections of 10 (0.46 um) clamped at one end. Its springs stay within 5 % of their rest
// lengths on average over the run (measured: 0.4 %, the particles' thermal motion against
// their stiff anchor springs), and its end fluctuates as equipartition says, within the
// issue's 5 %. Its springs are far stiffer than above (k_ap = 1800 against k_pa = 0.05), and
// the step's bias is larger: measured 7 % low at dt = tau_1 / 4 (three seeds), 3.3 % at
// tau_1 / 10, the step used here; 60,000 steps of correlation exp(-1/10) give a relative
// standard deviation of 1.8 %.
TEST_P(Overdamped, TheRealMicrotubuleIsPossible) {
  if (GetParam().label != "cpu") GTEST_SKIP() << "a statistical test: run on the cpu backend";
  const Units units = microtubule_units();
  const CalibrateResult calibrated = calibrate_overdamped(filament(2, 10),
                                                          2.2e-23 / units.flexural_rigidity_si(1));
  EXPECT_NEAR(units.flexural_rigidity_si(calibrated.ei_sim), 2.2e-23,
              2.2e-23 * CalibrateRequest{}.tolerance);
  EXPECT_LE(calibrated.params.anchor_distance, 5.0);
  const EndFluctuation f = end_fluctuation(GetParam().make, calibrated.params, liquid(1e-3, 300),
                                           60000, 10);
  EXPECT_LT(f.mean_strain, 0.05);
  EXPECT_NEAR(f.measured_m2 / f.expected_m2, 1.0, 0.05)
      << "dt " << f.time_step_s << " s, k_ap " << calibrated.params.k_ap << ", mean strain "
      << f.mean_strain;
}

// A free filament's thermal shapes: the tangent correlation of its section centroids decays as
// exp(-s / Lp) with Lp = EI / kT (EI the static one of the thesis's protocol). 12 sections of 5,
// kT set so that Lp = 10^4 L, dt = tau_free / 10 (tau_free = zeta L^4 / (EI 4.730^4)), 12,000
// shapes every tau_free / 2 after 5 tau_free. Not Lp ~ L: the network is then outside its
// linear regime and the filament is stiffer than its static EI (measured on this filament with
// this seed: ratio 1.21 at Lp = 100 L, 1.11 at 300 L, 1.05 at 10^3 L, 1.00 at 10^4 L, 0.98 at
// 10^5 L; the 10 x 10 filament falls apart at 100 L). Seeds 1-6 gave 1.000, 1.003, 0.961,
// 1.005, 1.001, 1.039 with 4000 shapes: a standard deviation of 2.6 %, as the blocks' estimate
// says (2-3 %); with 12,000 shapes this seed gives 1.027, the blocks' error 1.5 %.
// The step's bias (docs/model.md: theta = 1/2 keeps a linear mode's variance at any step; the
// clamped end's <y^2> is 2.5-4 % low at dt = tau_1 / 10, 4 tau_free) was not resolved here:
// the 10 x 10 filament at Lp = 10^3 L changed by 2 % from dt = tau_free / 10 to / 100, within
// its 9 % error. The 5 % is then about 3 standard deviations (seeded).
TEST_P(Overdamped, AFreeFilamentsTangentsDecorrelateOverEIOverKT) {
  if (GetParam().label != "cpu") GTEST_SKIP() << "a statistical test: run on the cpu backend";
  FreeFilamentRun run;
  run.samples = 12000;
  run.lp_over_length = 1e4;
  const FreeFilamentShapes s = free_filament_shapes(GetParam().make, filament(12, 5),
                                                    liquid(1e-3, 0), run);
  EXPECT_EQ(s.correlation.size(), 11u);
  EXPECT_GE(s.last_fitted, 8u);
  EXPECT_NEAR(s.measured_lp_m / s.expected_lp_m, 1.0, 0.05)
      << "Lp " << s.measured_lp_m << " +- " << s.lp_error_m << " m, tau_free "
      << s.filament.tau_free_s << " s";
}

// Newton's iterations on the nonlinear step (`newton_iterations`) take out the linearisation's
// bias at long steps: the same free filament, shapes and seed as above at dt = tau_free, ten
// times the step there, where the linearised step makes it stiffer (measured: Lp/(EI/kT) =
// 1.148, the blocks' error 0.008; 1.072 at tau_free / 2), with one iteration within the issue's
// 5 % (measured 0.999, error 0.007; 0.979 at tau_free / 2). Bounds: 1.10 is 3 of the seeds'
// standard deviations (1.5 % at 12,000 shapes, above) under the measured bias.
TEST_P(Overdamped, NewtonsIterationTakesOutTheLongStepsBias) {
  if (GetParam().label != "cpu") GTEST_SKIP() << "a statistical test: run on the cpu backend";
  FreeFilamentRun run;
  run.samples = 12000;
  run.lp_over_length = 1e4;
  run.steps_per_tau = 1;
  double ratio[2] = {0, 0};
  for (std::uint32_t iterations : {0u, 1u}) {
    Environment env = liquid(1e-3, 0);
    env.newton_iterations = iterations;
    const FreeFilamentShapes s = free_filament_shapes(GetParam().make, filament(12, 5), env, run);
    ratio[iterations] = s.measured_lp_m / s.expected_lp_m;
    std::printf("[ free filament at tau_free ] %u Newton iterations: Lp / (EI / kT) %.3f +- %.3f\n",
                iterations, ratio[iterations], s.lp_error_m / s.expected_lp_m);
  }
  EXPECT_GT(ratio[0], 1.10) << "the linearised step's bias at this step";
  EXPECT_NEAR(ratio[1], 1.0, 0.05);
}

// Every term of the step (springs, contacts, a trap, a constant force, gravity, thermal forces,
// reactions) as the reference computes it, 200 steps. The backends sum the contacts in other
// orders (the lammps backend per rank, its springs' reactions on rank 0), differences of 1e-16
// per operation; the implicit step damps rather than amplifies them (no mode grows), so the
// parity suite's double bound of 1e-9 diameters applies (test_parity.cpp), and to the
// reactions 0.2 of it per unit force as there.
TEST_P(Overdamped, StepsAsTheReferenceDoes) {
  const std::string& label = GetParam().label;
  if (label != "cpu_double" && label != "lammps")
    GTEST_SKIP() << "the double-precision backends (cpu_double, lammps)";
  const OverdampedScene scene = overdamped_scene();
  Simulation reference = start(scene, make_backend("reference"));
  Simulation other = start(scene, GetParam().make());
  RunReport a, b;
  for (int chunk = 0; chunk < 4; ++chunk) {
    a = reference.run(50);
    b = other.run(50);
  }
  EXPECT_GT(a.contacts, 0u) << "the beads must touch the filament";
  EXPECT_EQ(a.contacts, b.contacts);
  const NodeState x = reference.state(), y = other.state();
  double dx = 0, moved = 0;
  for (std::size_t i = 0; i < x.position.size(); ++i) {
    ASSERT_TRUE(is_finite(x.position[i]) && is_finite(y.position[i])) << "node " << i;
    dx = std::max(dx, norm(x.position[i] - y.position[i]));
    moved = std::max(moved, norm(x.position[i] - scene.system.nodes.position[i]));
  }
  EXPECT_GT(moved, 0.05) << "the scene must move";
  EXPECT_LT(dx, 1e-9);
  const std::vector<Vec3d> f = reference.fixed_reactions(), g = other.fixed_reactions();
  ASSERT_EQ(f.size(), g.size());
  ASSERT_GT(f.size(), 0u);
  double df = 0;
  for (std::size_t i = 0; i < f.size(); ++i) df = std::max(df, norm(f[i] - g[i]));
  EXPECT_LT(df, 50 * 0.2 * 1e-9);
  std::printf("[ overdamped vs reference ] position %.3g (nodes moved up to %.3g), reaction %.3g\n",
              dx, moved, df);
}

}  // namespace

INSTANTIATE_TEST_SUITE_P(Backends, Overdamped, testing::ValuesIn(all_backends()),
                         [](const auto& info) { return info.param.label; });

namespace {

// The networks of a system.
std::vector<std::uint32_t> networks_of(const System& s) {
  return spring_networks(s.nodes.fixed, s.nodes.drag_length, s.springs.size(), [&](std::size_t k) {
    return std::pair{s.springs[k].a, s.springs[k].b};
  });
}

std::uint32_t network_count(const std::vector<std::uint32_t>& of) {
  std::uint32_t n = 0;
  for (std::uint32_t p : of)
    if (p != no_component) n = std::max(n, p + 1);
  return n;
}

// The positions after steps of cycles first, first + 1, ... (`cycles` of them), and the last
// step's displacements: of the whole system, or (`only`) of the part one network makes up as a
// lammps rank holds it: the network's nodes and the fixed nodes its springs reach, numbered in
// increasing order, its springs in order, each node's id its index in the whole.
struct Stepped {
  std::vector<Vec3d> x, dx;
};
Stepped stepped(const System& s, const OverdampedConstants& k, const std::vector<Vec3d>& f,
                std::uint64_t first, std::uint64_t cycles, std::uint32_t only = no_component) {
  Stepped r{s.nodes.position, std::vector<Vec3d>(s.nodes.size())};
  OverdampedStep step;
  if (only == no_component) {
    step.load(s);
    for (std::uint64_t c = first; c < first + cycles; ++c)
      EXPECT_EQ(step.step(k, c, r.x, f, r.dx), RunStatus::no_node);
    return r;
  }
  const std::vector<std::uint32_t> of = networks_of(s);
  std::vector<std::uint8_t> held(s.nodes.size(), 0);
  std::vector<Spring> springs;
  for (const Spring& sp : s.springs)
    if (of[sp.a] == only || of[sp.b] == only) {
      springs.push_back(sp);
      held[sp.a] = held[sp.b] = 1;
    }
  for (std::size_t i = 0; i < s.nodes.size(); ++i) held[i] = held[i] || of[i] == only;
  std::vector<std::uint32_t> ids, local(s.nodes.size(), no_component);
  std::vector<std::uint8_t> fixed;
  std::vector<double> drag;
  std::vector<Vec3d> x, part_f;
  for (std::uint32_t i = 0; i < s.nodes.size(); ++i) {
    if (!held[i]) continue;
    local[i] = std::uint32_t(ids.size());
    ids.push_back(i);
    fixed.push_back(s.nodes.fixed[i]);
    drag.push_back(s.nodes.drag_length[i]);
    x.push_back(s.nodes.position[i]);
    part_f.push_back(f[i]);
  }
  for (Spring& sp : springs) sp.a = local[sp.a], sp.b = local[sp.b];
  step.load(springs, fixed, drag, ids);
  std::vector<Vec3d> dx(ids.size());
  for (std::uint64_t c = first; c < first + cycles; ++c)
    EXPECT_EQ(step.step(k, c, x, part_f, dx), RunStatus::no_node);
  for (std::size_t l = 0; l < ids.size(); ++l) r.x[ids[l]] = x[l], r.dx[ids[l]] = dx[l];
  return r;
}

// Each network stepped as a part (`stepped`) against the whole step: bit for bit.
void expect_part_as_whole(const System& s, const OverdampedConstants& k,
                          const std::vector<Vec3d>& f, std::uint64_t first, std::uint64_t cycles) {
  const std::vector<std::uint32_t> of = networks_of(s);
  const std::uint32_t networks = network_count(of);
  const Stepped all = stepped(s, k, f, first, cycles);
  for (std::uint32_t p = 0; p < networks; ++p) {
    const Stepped one = stepped(s, k, f, first, cycles, p);
    for (std::size_t i = 0; i < s.nodes.size(); ++i) {
      if (of[i] == p) {
        ASSERT_EQ(one.dx[i], all.dx[i]) << "node " << i << " of network " << p;
        ASSERT_EQ(one.x[i], all.x[i]) << "node " << i << " of network " << p;
      } else {
        ASSERT_EQ(one.x[i], s.nodes.position[i]) << "node " << i << " is not network " << p << "'s";
      }
    }
  }
}

}  // namespace

// The step's networks (what the lammps backend shares among its ranks), and a part of the
// system that one network makes up, renumbered, stepping as the whole system's step does: the
// filament and beads of overdamped_scene.h, each network alone equal to its part of the whole
// step, bit for bit (the same arithmetic, the thermal forces keyed by the nodes' ids).
TEST(OverdampedStep, StepsAPartOfTheSystemAsTheWholeStepDoes) {
  const OverdampedScene scene = overdamped_scene();
  const System& s = scene.system;
  const std::vector<std::uint32_t> of = networks_of(s);
  std::vector<std::size_t> sizes;
  for (std::size_t i = 0; i < s.nodes.size(); ++i) {
    EXPECT_EQ(of[i] == no_component, s.nodes.fixed[i] != 0) << "node " << i;
    if (of[i] == no_component) continue;
    if (of[i] >= sizes.size()) sizes.resize(of[i] + 1, 0);
    ++sizes[of[i]];
  }
  ASSERT_EQ(sizes.size(), 4u) << "the filament and three beads";
  EXPECT_EQ(sizes[of[scene.bead]], 1u);
  for (std::size_t n : sizes) EXPECT_GT(n, 0u) << "numbered without gaps";
  const OverdampedConstants k = overdamped_constants(scene.environment, s.units);
  expect_part_as_whole(s, k, std::vector<Vec3d>(s.nodes.size(), Vec3d{0.01, 0, 0}), 7, 1);
}

// Copies of one network are solved eight at a time, one lane each (block_factor.h,
// overdamped_lanes.h): nine copies of the scene's filament and beads, each moved and bent a
// little (so that every lane has numbers of its own), solved whole (a batch of eight filaments,
// one of the ninth, batches of beads) and each alone (a batch of one): bit for bit the same.
TEST(OverdampedStep, CopiesSolvedTogetherGiveWhatEachGivesAlone) {
  const System one = overdamped_scene().system;
  System s;
  s.units = one.units;
  for (std::uint32_t copy = 0; copy < 9; ++copy) {
    const auto first = std::uint32_t(s.nodes.size());
    for (std::uint32_t i = 0; i < one.nodes.size(); ++i) {
      const Vec3d bend{0, 0.01 * copy * std::sin(0.3 * i), 0.005 * copy * std::cos(0.7 * i)};
      s.nodes.add(one.nodes.kind[i], one.nodes.position[i] + Vec3d{0, 0, 20.0 * copy} + bend,
                  one.nodes.radius[i], one.nodes.object[i] + 2 * copy, one.nodes.fixed[i] != 0);
      s.nodes.drag_length.back() = one.nodes.drag_length[i];
    }
    for (Spring sp : one.springs) {
      sp.a += first, sp.b += first;
      sp.k_a *= 1 + 0.01 * copy;  // constants of its own too (the forces keep an energy)
      sp.k_b *= 1 + 0.01 * copy;
      s.springs.push_back(sp);
    }
  }
  ASSERT_EQ(network_count(networks_of(s)), 36u) << "nine filaments and 27 beads";
  const OverdampedConstants k = overdamped_constants(overdamped_scene().environment, s.units);
  std::vector<Vec3d> f(s.nodes.size());
  for (std::size_t i = 0; i < f.size(); ++i) f[i] = {0.01 * std::sin(double(i)), 0.02, 0};
  expect_part_as_whole(s, k, f, 0, 3);
  // With Newton's iteration a calm network starts its step from the last one's factorisation,
  // each as it would alone: 12 steps, from the second on most copies reuse, at a step long
  // enough (6 times the scene's) that some are not calm.
  OverdampedConstants newton = k;
  newton.newton_iterations = 1;
  newton.time_step *= 6;
  expect_part_as_whole(s, newton, f, 0, 12);
}

// The cuda backend says where the overdamped dynamics runs instead.
TEST(OverdampedOnCuda, RefusesWithTheBackendsThatRunIt) {
  const std::vector<BackendCase> cases = all_backends();
  const auto cuda = std::find_if(cases.begin(), cases.end(),
                                 [](const BackendCase& c) { return c.label == "cuda"; });
  if (cuda == cases.end()) GTEST_SKIP() << "this build has no cuda backend";
  if (!cuda->unavailable.empty()) GTEST_SKIP() << cuda->unavailable;
  System s;
  s.nodes.add(NodeKind::particle, {}, 0.5);
  Simulation sim(s, cuda->make(), liquid(1e-3, 0));
  EXPECT_THROW(sim.run(1), ParameterError);
}

}  // namespace tsg::test
