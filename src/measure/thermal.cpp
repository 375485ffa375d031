#include "measure/thermal.h"

#include <cmath>
#include <numbers>

#include "core/cycle_constants.h"
#include "core/simulation.h"
#include "measure/bend.h"
#include "measure/linear.h"

namespace tsg {
namespace {

constexpr double beta_clamped = 1.8751040687;

double kelvin_for(double kT_sim, const Units& u) {
  return kT_sim * u.energy_j(1) / boltzmann_j_per_k;
}

Cantilever physical_cantilever(const TensegrityParams& p) {
  Cantilever c = make_cantilever(overdamped_params(p), 1, 1e-4);
  c.system.units = microtubule_units();
  return c;
}

// The clamped filament in simulation units: compliance, EI, zeta, tau_1.
struct Linear {
  double compliance, ei, zeta, tau1;
};
Linear linear(const Cantilever& c, const Environment& env) {
  Linear l;
  l.compliance = bend_static(c).deflection_end / c.push;
  l.ei = cantilever_ei(1, c.length, l.compliance);
  const OverdampedConstants k = overdamped_constants(env, c.system.units);
  l.zeta = k.viscosity * c.system.nodes.drag_length[c.object.particles.back()];
  l.tau1 = l.zeta * std::pow(c.length, 4) / (l.ei * std::pow(beta_clamped, 4));
  return l;
}

ClampedFilament in_si(const Linear& l, const Cantilever& c) {
  const Units& u = c.system.units;
  ClampedFilament f;
  f.length_m = u.length_m(c.length);
  f.compliance = u.length_m(l.compliance) / u.force_n(1);
  f.ei_n_m2 = u.flexural_rigidity_si(l.ei);
  f.zeta_pa_s = u.force_n(l.zeta) / (u.diameter_m * u.diameter_m);  // force s / d^2
  f.tau1_s = l.tau1;
  return f;
}

}  // namespace

Environment liquid(double viscosity, double kelvin, double implicitness) {
  Environment env;
  env.dynamics = "overdamped";
  env.viscosity = viscosity;
  env.temperature_kelvin = kelvin;
  env.implicitness = implicitness;
  return env;
}

Diffusion bead_diffusion(const BackendFactory& backend, const Environment& given,
                         std::uint32_t beads, std::uint32_t steps, double time_step) {
  System s;
  s.units = microtubule_units();
  const std::uint32_t side = std::uint32_t(std::ceil(std::cbrt(double(beads))));
  for (std::uint32_t i = 0; i < beads; ++i)
    s.nodes.add(NodeKind::particle,
                {10.0 * (i % side), 10.0 * (i / side % side), 10.0 * (i / side / side)}, 0.5);
  Environment env = given;
  env.time_step = time_step;
  Simulation sim(s, backend(), env);
  double sum = 0;
  Diffusion d;
  for (std::uint32_t step = 0; step < steps; ++step) {
    sim.run(1);
    for (const Vec3d& v : sim.state().velocity) {  // the displacement of the step
      sum += dot(v, v);
      d.samples += 3;
    }
  }
  const double m = s.units.diameter_m;
  d.measured_m2_per_s = sum / double(d.samples) * m * m / (2 * time_step);
  d.expected_m2_per_s = boltzmann_j_per_k * env.temperature_kelvin /
                        (6 * std::numbers::pi * env.viscosity * 0.5 * m);
  return d;
}

ClampedFilament clamped_filament(const TensegrityParams& p, const Environment& env) {
  const Cantilever c = physical_cantilever(p);
  return in_si(linear(c, env), c);
}

EndFluctuation end_fluctuation(const BackendFactory& backend, const TensegrityParams& p,
                               Environment env, std::uint32_t steps, double steps_per_tau,
                               double rms_fraction) {
  const Cantilever c = physical_cantilever(p);
  const Linear l = linear(c, env);
  const Units& u = c.system.units;
  if (rms_fraction > 0) {
    const double rms = rms_fraction * c.length;
    env.temperature_kelvin = kelvin_for(rms * rms / l.compliance, u);
  }
  env.time_step = l.tau1 / steps_per_tau;
  const double kT = overdamped_constants(env, u).kT;
  Simulation sim(c.system, backend(), env);
  const std::uint32_t end = c.object.particles.back();
  const Vec3d rest = c.system.nodes.position[end];
  sim.run(std::uint64_t(std::ceil(20 * steps_per_tau)));  // 20 tau_1 to forget the start
  double sum = 0, strain = 0;
  std::uint64_t strain_samples = 0;
  for (std::uint32_t i = 0; i < steps; ++i) {
    sim.run(1);
    const NodeState st = sim.state();
    const Vec3d y = st.position[end] - rest;
    sum += y.y * y.y + y.z * y.z;
    if (i % 100 == 0)
      for (const Spring& sp : c.system.springs) {
        strain += std::abs(norm(st.position[sp.b] - st.position[sp.a]) / sp.rest - 1);
        ++strain_samples;
      }
  }
  EndFluctuation r;
  r.filament = in_si(l, c);
  r.time_step_s = env.time_step;
  r.kT_j = u.energy_j(kT);
  r.steps = steps;
  r.measured_m2 = u.length_m(u.length_m(sum / (2.0 * steps)));
  r.expected_m2 = r.kT_j * r.filament.compliance;
  r.mean_strain = strain / double(strain_samples);
  return r;
}

Relaxation released_cantilever(const BackendFactory& backend, const TensegrityParams& p,
                               Environment env) {
  const Cantilever c = physical_cantilever(p);
  const Linear l = linear(c, env);
  env.temperature_kelvin = 0;
  env.time_step = l.tau1 / 100;
  std::vector<Vec3d> load(c.system.nodes.size());
  const std::uint32_t end = c.object.particles.back();
  load[end] = {0, 0.01 * c.length / l.compliance, 0};  // y(L) = 1 % of L
  const std::vector<Vec3d> u = static_displacement(c.system, load);
  System bent = c.system;
  for (std::size_t i = 0; i < u.size(); ++i) bent.nodes.position[i] += u[i];
  Simulation sim(bent, backend(), env);
  sim.run(100);
  double st = 0, sy = 0, stt = 0, sty = 0;
  int n = 0;
  for (int i = 0; i <= 200; ++i, sim.run(1)) {
    const double time = (100.0 + i) * env.time_step;
    const double y = std::log(sim.state().position[end].y - c.system.nodes.position[end].y);
    st += time;
    sy += y;
    stt += time * time;
    sty += time * y;
    ++n;
  }
  Relaxation r;
  r.filament = in_si(l, c);
  r.measured_tau_s = -(n * stt - st * st) / (n * sty - st * sy);
  return r;
}

}  // namespace tsg
