#include "measure/thermal.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/cycle_constants.h"
#include "core/simulation.h"
#include "measure/bend.h"
#include "measure/linear.h"

namespace tsg {
namespace {

double kelvin_for(double kT_sim, const Units& u) {
  return kT_sim * u.energy_j(1) / boltzmann_j_per_k;
}

Cantilever physical_cantilever(const TensegrityParams& p,
                               const Units& units = microtubule_units()) {
  Cantilever c = make_cantilever(overdamped_params(p), 1, 1e-4);
  c.system.units = units;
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
  l.tau1 = first_mode_time(l.zeta, c.length, l.ei, beta_clamped);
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

// A free filament's shapes accumulated over independent blocks of the run, whose spread gives
// the statistical error of the fitted Lp.
struct Blocks {
  std::vector<TangentCorrelation> block;
  TangentCorrelation all() const {
    TangentCorrelation t;
    for (const TangentCorrelation& b : block) t.merge(b);
    return t;
  }
  // The standard error of the mean of the blocks' Lp (in segments).
  double lp_error() const {
    double sum = 0, sum2 = 0;
    for (const TangentCorrelation& b : block) {
      const double lp = fit_persistence_length(b.mean(), 1).lp;
      sum += lp;
      sum2 += lp * lp;
    }
    const double n = double(block.size());
    return std::sqrt(std::max(0.0, sum2 / n - sum * sum / (n * n)) / (n - 1));
  }
};

}  // namespace

double first_mode_time(double zeta, double length, double ei, double beta) {
  return zeta * std::pow(length, 4) / (ei * std::pow(beta, 4));
}

std::vector<Vec3d> section_centroids(const std::vector<Vec3d>& position, const ObjectNodes& f) {
  const std::size_t sections = f.anchor_sets.size() - 1;
  const std::size_t per = f.particles.size() / sections;
  std::vector<Vec3d> c(sections);
  for (std::size_t k = 0; k < sections; ++k) {
    Vec3d sum{};
    for (std::size_t i = 0; i < per; ++i) sum += position[f.particles[k * per + i]];
    c[k] = sum * (1 / double(per));
  }
  return c;
}

void TangentCorrelation::add(const std::vector<Vec3d>& axis) {
  std::vector<Vec3d> t(axis.size() - 1);
  for (std::size_t k = 0; k + 1 < axis.size(); ++k) {
    const Vec3d d = axis[k + 1] - axis[k];
    t[k] = d * (1 / norm(d));
  }
  if (sum_.empty()) {
    sum_.assign(t.size(), 0);
    pairs_.assign(t.size(), 0);
  }
  for (std::size_t s = 0; s < t.size(); ++s)
    for (std::size_t k = 0; k + s < t.size(); ++k) {
      sum_[s] += dot(t[k], t[k + s]);
      ++pairs_[s];
    }
  ++axes_;
}

std::vector<double> TangentCorrelation::mean() const {
  std::vector<double> c(sum_.size());
  for (std::size_t s = 0; s < c.size(); ++s) c[s] = sum_[s] / double(pairs_[s]);
  return c;
}

void TangentCorrelation::merge(const TangentCorrelation& other) {
  if (sum_.empty()) {
    *this = other;
    return;
  }
  for (std::size_t s = 0; s < sum_.size(); ++s) {
    sum_[s] += other.sum_[s];
    pairs_[s] += other.pairs_[s];
  }
  axes_ += other.axes_;
}

PersistenceFit fit_persistence_length(const std::vector<double>& correlation, double spacing) {
  // Separations from 2 segments (tangents that share no axis point), while C(s) > 0.1 (its
  // logarithm's noise grows as 1 / C); unweighted, with a free intercept.
  PersistenceFit f;
  f.first = 2;
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::uint32_t s = f.first; s < correlation.size() && correlation[s] > 0.1; ++s) {
    const double x = s * spacing, y = std::log(correlation[s]);
    n += 1;
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    f.last = s;
  }
  if (n < 2) return f;
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  f.lp = -1 / slope;
  f.amplitude = std::exp((sy - slope * sx) / n);
  return f;
}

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

FreeFilament free_filament(const TensegrityParams& p, const Environment& env, const Units& units) {
  const Cantilever c = physical_cantilever(p, units);
  const Linear l = linear(c, env);
  const double ei = bend_static(make_small_deflection_cantilever(overdamped_params(p))).ei_sim;
  const ClampedFilament clamped = in_si(l, c);
  FreeFilament f;
  f.length_m = clamped.length_m;
  f.ei_n_m2 = c.system.units.flexural_rigidity_si(ei);
  f.zeta_pa_s = clamped.zeta_pa_s;
  f.tau_free_s = first_mode_time(l.zeta, c.length, ei, beta_free);
  return f;
}

FreeFilamentShapes free_filament_shapes(const BackendFactory& backend, const TensegrityParams& p,
                                        Environment env, const FreeFilamentRun& run) {
  const Units u = microtubule_units();
  FreeFilamentShapes r;
  r.filament = free_filament(p, env);
  if (run.lp_over_length > 0)
    env.temperature_kelvin = r.filament.ei_n_m2 / (run.lp_over_length * r.filament.length_m) /
                             boltzmann_j_per_k;
  const double tau = r.filament.tau_free_s;
  env.time_step = tau / run.steps_per_tau;
  System s;
  s.units = u;
  const ObjectNodes f = add_tensegrity(s, overdamped_params(p), CentreLine::straight({}, {1, 0, 0}),
                                       0);
  Simulation sim(s, backend(), env);
  r.equilibration_steps = std::uint64_t(std::ceil(run.equilibration_tau * run.steps_per_tau));
  r.steps_between_samples = std::max<std::uint64_t>(
      1, std::llround(run.sample_every_tau * run.steps_per_tau));
  sim.run(r.equilibration_steps);
  Blocks sections;
  const std::uint32_t blocks = 10;
  sections.block.resize(blocks);
  for (std::uint32_t i = 0; i < run.samples; ++i) {
    sim.run(r.steps_between_samples);
    sections.block[std::uint64_t(i) * blocks / run.samples].add(
        section_centroids(sim.state().position, f));
  }
  r.time_step_s = env.time_step;
  r.kT_j = u.energy_j(overdamped_constants(env, u).kT);
  r.samples = run.samples;
  r.steps = std::uint64_t(run.samples) * r.steps_between_samples;
  r.segment_m = u.length_m(p.section_length);
  r.correlation = sections.all().mean();
  const PersistenceFit fit = fit_persistence_length(r.correlation, 1);
  r.measured_lp_m = u.length_m(fit.lp * p.section_length);
  r.lp_error_m = u.length_m(sections.lp_error() * p.section_length);
  r.amplitude = fit.amplitude;
  r.first_fitted = fit.first;
  r.last_fitted = fit.last;
  r.expected_lp_m = r.filament.ei_n_m2 / r.kT_j;
  return r;
}

}  // namespace tsg
