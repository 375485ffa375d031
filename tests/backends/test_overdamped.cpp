// The overdamped dynamics (docs/model.md) against closed forms and polymer physics, one test
// body per backend that runs it (the cuda backend's sparse solves do not exist yet: it refuses
// with a message, checked once).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "backends/backend_cases.h"
#include "core/cycle_constants.h"
#include "core/error.h"
#include "core/simulation.h"
#include "measure/bend.h"
#include "measure/calibrate.h"
#include "measure/linear.h"

namespace tsg::test {
namespace {

constexpr double pi = std::numbers::pi;

class Overdamped : public testing::TestWithParam<BackendCase> {
 protected:
  void SetUp() override {
    TSG_SKIP_IF_UNAVAILABLE(GetParam());
    if (GetParam().label == "cuda") GTEST_SKIP() << "the overdamped step runs on the host";
  }
  Simulation simulate(System s, Environment env) {
    return Simulation(std::move(s), GetParam().make(), env);
  }
};

Environment overdamped(double kelvin, double time_step, double theta = 0.5) {
  Environment env;
  env.dynamics = "overdamped";
  env.viscosity = 1e-3;
  env.temperature_kelvin = kelvin;
  env.time_step = time_step;
  env.implicitness = theta;
  return env;
}

// The temperature at which kT is `kT` simulation energies in these units.
double kelvin_for(double kT, const Units& u) { return kT * u.energy_j(1) / boltzmann_j_per_k; }

// A cantilever in overdamped units (the thesis's microtubule units), its end's compliance
// (deflection per force on the last particle, from the static solve), EI from it (Eq. 25) and
// its first mode's relaxation time tau_1 = zeta L^4 / (EI beta_1^4), zeta the particles' drag
// per length (one particle per diameter).
struct ThermalCantilever {
  Cantilever c;
  double compliance = 0, ei = 0, zeta = 0, tau1 = 0;
};

ThermalCantilever thermal_cantilever(std::uint32_t sections, std::uint32_t section_length,
                                     const Environment& env) {
  TensegrityParams p;
  p.n_sections = sections;
  p.section_length = section_length;
  p.k_pa = 0.5 / section_length;  // one k_pa for all sets: an energy (docs/model.md)
  ThermalCantilever t;
  t.c = make_cantilever(p, 1, 1e-4);
  t.c.system.units = microtubule_units();
  t.compliance = bend_static(t.c).deflection_end / t.c.push;
  t.ei = cantilever_ei(1, t.c.length, t.compliance);
  const OverdampedConstants k = overdamped_constants(env, t.c.system.units);
  t.zeta = k.viscosity * t.c.system.nodes.drag_length[t.c.object.particles.back()];
  const double beta1 = 1.8751040687;
  t.tau1 = t.zeta * std::pow(t.c.length, 4) / (t.ei * std::pow(beta1, 4));
  return t;
}

// A free sphere diffuses with D = kT / (6 pi eta a) (Stokes-Einstein). 1000 beads far apart,
// 50 steps: 150,000 squared displacements per component, whose mean has a relative standard
// deviation of sqrt(2 / 150000) = 0.37 %; the 2 % is 5.4 of those.
TEST_P(Overdamped, AFreeBeadDiffusesWithStokesEinstein) {
  System s;
  s.units = microtubule_units();
  for (int i = 0; i < 1000; ++i)
    s.nodes.add(NodeKind::particle, {10.0 * (i % 10), 10.0 * (i / 10 % 10), 10.0 * (i / 100)}, 0.5);
  const Environment env = overdamped(300, 1e-6);
  Simulation sim = simulate(s, env);
  double sum = 0;
  std::size_t samples = 0;
  for (int step = 0; step < 50; ++step) {
    sim.run(1);
    for (const Vec3d& v : sim.state().velocity) {  // the displacement of the step
      sum += dot(v, v);
      samples += 3;
    }
  }
  const double d = s.units.diameter_m;
  const double measured = sum / double(samples) * d * d / (2 * env.time_step);
  const double expected = boltzmann_j_per_k * 300 / (6 * pi * env.viscosity * 0.5 * d);
  EXPECT_NEAR(measured / expected, 1.0, 0.02);
}

// The fixed point of the step is force balance, whatever the implicitness: a cantilever pushed
// at its end settles where the static solve of measure/linear.h puts it. Both solve the same
// linear problem at small deflection (1 % of L), so they agree to the geometric nonlinearity
// left at that deflection, well below 1e-3 of y(L).
TEST_P(Overdamped, ACantileverSettlesAtTheStaticSolve) {
  TensegrityParams p;
  p.n_sections = 3;
  p.section_length = 5;
  const Cantilever c = make_small_deflection_cantilever(p, 1);
  const double expected = bend_static(c).deflection_end;
  Cantilever physical = c;
  physical.system.units = microtubule_units();
  const double tau1 = thermal_cantilever(3, 5, overdamped(0, 1)).tau1;
  for (double theta : {1.0, 0.6}) {
    Simulation sim = simulate(physical.system, overdamped(0, tau1 / 10, theta));
    sim.set_force(c.object.particles.back(), {0, c.push, 0});
    sim.run(2000);  // 200 tau_1
    const double y = sim.state().position[c.object.particles.back()].y;
    EXPECT_NEAR(y / expected, 1.0, 1e-3) << "theta " << theta;
  }
}

// Equipartition for a linear network of forces with an energy (one k_pa for every set): the end
// of a clamped filament fluctuates with <y^2> = kT x its compliance = L^3 kT / (3 EI) in each
// transverse direction. kT is set so that the end's rms deflection is 0.5 % of L (the linear
// regime); dt = tau_1 / 4 with theta = 1/2. Measured with 200,000 steps, <y^2> is 2.8 % low at
// this step (0.7 % at tau_1 / 10, 7.5 % at tau_1: docs/model.md). Here 30,000 steps of
// correlation exp(-1/4) give about 3,700 independent samples per direction, a relative
// standard deviation of the mean square of 1.6 % in the two directions together: the
// issue's 5 % is the bias plus 1.4 of those.
TEST_P(Overdamped, AClampedEndFluctuatesAsEquipartitionSays) {
  if (GetParam().label != "reference" && GetParam().label != "cpu")
    GTEST_SKIP() << "a statistical test: run on the reference and cpu backends only";
  Environment env = overdamped(0, 1);
  ThermalCantilever t = thermal_cantilever(3, 5, env);
  const double rms = 0.005 * t.c.length;
  const double kT = rms * rms / t.compliance;
  env.temperature_kelvin = kelvin_for(kT, t.c.system.units);
  env.time_step = t.tau1 / 4;
  Simulation sim = simulate(t.c.system, env);
  const std::uint32_t end = t.c.object.particles.back();
  const Vec3d rest = t.c.system.nodes.position[end];
  sim.run(100);
  double sum = 0;
  const int steps = 30000;
  for (int i = 0; i < steps; ++i) {
    sim.run(1);
    const Vec3d u = sim.state().position[end] - rest;
    sum += u.y * u.y + u.z * u.z;
  }
  const double measured = sum / (2.0 * steps);
  EXPECT_NEAR(measured / (kT * t.compliance), 1.0, 0.05) << "tau_1 " << t.tau1 << " s, kT " << kT;
}

// A clamped filament bent by a load on its end and released relaxes in its first mode with
// tau_1 = zeta L^4 / (EI beta_1^4). The static shape under an end load is 97 % the first mode;
// the higher ones (tau_2 = tau_1 / 40) are gone after one tau_1. The decay time is fitted to
// ln y(L) over [tau_1, 3 tau_1], with dt = tau_1 / 100 and theta = 1/2 (second order: its
// error in tau is (dt/tau)^2 / 12, 1e-5). The filament is not quite an Euler-Bernoulli beam:
// measured, tau / tau_1 is 1.068, 1.045, 1.034, 1.025 at 4, 6, 8, 12 sections of 10 (the
// springs' own compliance, which falls off as 1/L): 8 sections, within the 5 %.
TEST_P(Overdamped, AReleasedCantileverRelaxesWithTheFirstModeTime) {
  Environment env = overdamped(0, 1);
  ThermalCantilever t = thermal_cantilever(8, 10, env);
  env.time_step = t.tau1 / 100;
  std::vector<Vec3d> load(t.c.system.nodes.size());
  const std::uint32_t end = t.c.object.particles.back();
  load[end] = {0, 0.01 * t.c.length / t.compliance, 0};  // y(L) = 1 % of L
  const std::vector<Vec3d> u = static_displacement(t.c.system, load);
  System bent = t.c.system;
  for (std::size_t i = 0; i < u.size(); ++i) bent.nodes.position[i] += u[i];
  Simulation sim = simulate(bent, env);
  sim.run(100);
  double st = 0, sy = 0, stt = 0, sty = 0;
  int n = 0;
  for (int i = 0; i <= 200; ++i, sim.run(1)) {
    const double time = (100.0 + i) * env.time_step;
    const double y = std::log(sim.state().position[end].y - t.c.system.nodes.position[end].y);
    st += time;
    sy += y;
    stt += time * time;
    sty += time * y;
    ++n;
  }
  const double slope = (n * sty - st * sy) / (n * stt - st * st);
  EXPECT_NEAR(-1 / slope / t.tau1, 1.0, 0.05) << "tau_1 " << t.tau1 << " s";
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
  CalibrateRequest q;
  q.start.n_sections = 2;
  q.start.section_length = 10;
  q.start.k_pa = 0.05;
  q.fix_anchor_distance = q.fix_length = true;
  q.stability_limited = false;
  q.ei_sim = 2.2e-23 / units.flexural_rigidity_si(1);
  const CalibrateResult calibrated = calibrate(q);
  EXPECT_NEAR(units.flexural_rigidity_si(calibrated.ei_sim), 2.2e-23, 2.2e-23 * q.tolerance);
  EXPECT_LE(calibrated.params.anchor_distance, 5.0);

  Environment env = overdamped(300, 1);
  Cantilever c = make_cantilever(calibrated.params, 1, 1e-4);
  c.system.units = units;
  const double compliance = bend_static(c).deflection_end / c.push;
  const double kT = boltzmann_j_per_k * 300 / units.energy_j(1);
  const OverdampedConstants k = overdamped_constants(env, units);
  const double zeta = k.viscosity * c.system.nodes.drag_length[c.object.particles.back()];
  const double ei = cantilever_ei(1, c.length, compliance);
  env.time_step = zeta * std::pow(c.length, 4) / (ei * std::pow(1.8751040687, 4)) / 10;
  Simulation sim = simulate(c.system, env);
  const std::uint32_t end = c.object.particles.back();
  const Vec3d rest = c.system.nodes.position[end];
  sim.run(100);
  double sum = 0, strain = 0;
  const int steps = 60000;
  for (int i = 0; i < steps; ++i) {
    sim.run(1);
    const NodeState st = sim.state();
    const Vec3d u = st.position[end] - rest;
    sum += u.y * u.y + u.z * u.z;
    if (i % 100 == 0)
      for (const Spring& sp : c.system.springs)
        strain += std::abs(norm(st.position[sp.b] - st.position[sp.a]) / sp.rest - 1) /
                  double(c.system.springs.size() * steps / 100);
  }
  EXPECT_LT(strain, 0.05);
  EXPECT_NEAR(sum / (2.0 * steps) / (kT * compliance), 1.0, 0.05)
      << "dt " << env.time_step << " s, k_ap " << calibrated.params.k_ap << ", mean strain "
      << strain;
}

}  // namespace

INSTANTIATE_TEST_SUITE_P(Backends, Overdamped, testing::ValuesIn(all_backends()),
                         [](const auto& info) { return info.param.label; });

// The cuda backend says where the overdamped dynamics runs instead.
TEST(OverdampedOnCuda, RefusesWithTheBackendsThatRunIt) {
  const std::vector<BackendCase> cases = all_backends();
  const auto cuda = std::find_if(cases.begin(), cases.end(),
                                 [](const BackendCase& c) { return c.label == "cuda"; });
  if (cuda == cases.end()) GTEST_SKIP() << "this build has no cuda backend";
  if (!cuda->unavailable.empty()) GTEST_SKIP() << cuda->unavailable;
  System s;
  s.nodes.add(NodeKind::particle, {}, 0.5);
  Simulation sim(s, cuda->make(), overdamped(0, 1e-6));
  EXPECT_THROW(sim.run(1), ParameterError);
}

}  // namespace tsg::test
