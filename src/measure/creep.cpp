#include "measure/creep.h"

#include <cmath>

#include "core/simulation.h"

namespace tsg {

ExponentialFit fit_exponential(const std::vector<double>& t, const std::vector<double>& y,
                               bool rising) {
  auto shape = [&](double tau, std::size_t k) {
    const double e = std::exp(-t[k] / tau);
    return rising ? 1 - e : e;
  };
  auto solve = [&](double tau, double& amplitude) {
    double gy = 0, gg = 0;
    for (std::size_t k = 0; k < t.size(); ++k) {
      gy += shape(tau, k) * y[k];
      gg += shape(tau, k) * shape(tau, k);
    }
    amplitude = gg > 0 ? gy / gg : 0;
    double sse = 0;
    for (std::size_t k = 0; k < t.size(); ++k) {
      const double e = y[k] - amplitude * shape(tau, k);
      sse += e * e;
    }
    return sse;
  };
  const double span = std::max(t.back() - t.front(), 1.0);
  double lo = std::log(span * 1e-4), hi = std::log(span * 10);
  const double g = (std::sqrt(5.0) - 1) / 2;
  double a, b = 0;
  for (int it = 0; it < 200; ++it) {
    const double m1 = hi - g * (hi - lo), m2 = lo + g * (hi - lo);
    if (solve(std::exp(m1), a) < solve(std::exp(m2), b))
      hi = m2;
    else
      lo = m1;
  }
  ExponentialFit f;
  f.tau = std::exp(0.5 * (lo + hi));
  const double sse = solve(f.tau, f.amplitude);
  double mean = 0, sst = 0;
  for (double v : y) mean += v / double(y.size());
  for (double v : y) sst += (v - mean) * (v - mean);
  f.r2 = sst > 0 ? 1 - sse / sst : 0;
  return f;
}

std::vector<double> fitted_deflection(const CreepResult& r) {
  std::vector<double> fit;
  const double release = double(r.release_cycle);
  for (double t : r.cycle)
    fit.push_back(t <= release ? r.load.amplitude * (1 - std::exp(-t / r.load.tau))
                               : r.recovery.amplitude * std::exp(-(t - release) / r.recovery.tau));
  return fit;
}

CreepResult creep(const Cantilever& c, std::unique_ptr<Backend> backend, std::uint64_t sample_every,
                  std::uint64_t max_cycles) {
  Environment env;
  Simulation sim(c.system, std::move(backend), env);
  const auto& p = c.object.particles;
  const std::uint32_t tip = p.back();
  const double y0 = c.system.nodes.position[tip].y;
  for (std::size_t k = p.size() - c.pushed; k < p.size(); ++k) sim.set_force(p[k], {0, c.push, 0});
  CreepResult r;
  auto sample = [&] {
    r.cycle.push_back(double(sim.cycle()));
    r.deflection.push_back(sim.state().position[tip].y - y0);
  };
  // Runs until the change per window has shrunk so that the creep left (change q / (1 - q))
  // is below 0.1 % of the total movement of this branch.
  auto settle = [&](double start, std::uint64_t min_cycles) {
    const std::uint64_t window = 20 * sample_every, begin = sim.cycle();
    double last = start, last_change = 0;
    while (sim.cycle() < max_cycles) {
      for (std::uint64_t k = 0; k < window / sample_every; ++k) {
        sim.run(sample_every);
        sample();
      }
      const double y = r.deflection.back(), change = std::abs(y - last);
      if (sim.cycle() - begin >= min_cycles && last_change > 0 && change < last_change) {
        const double q = change / last_change;
        if (change * q / (1 - q) < 1e-3 * std::abs(y - start)) return true;
      }
      last = y;
      last_change = change;
    }
    return false;
  };
  sample();
  const bool loaded = settle(0.0, 0);
  r.release_cycle = sim.cycle();
  const double y_release = r.deflection.back();
  sim.clear_forces();
  const bool recovered = settle(y_release, r.release_cycle);
  r.converged = loaded && recovered;

  std::vector<double> tl, yl, tr, yr;
  for (std::size_t k = 0; k < r.cycle.size(); ++k) {
    if (r.cycle[k] <= double(r.release_cycle)) {
      tl.push_back(r.cycle[k]);
      yl.push_back(r.deflection[k]);
    } else {
      tr.push_back(r.cycle[k] - double(r.release_cycle));
      yr.push_back(r.deflection[k]);
    }
  }
  r.load = fit_exponential(tl, yl, true);
  r.recovery = fit_exponential(tr, yr, false);
  const double y_final = yr.back();
  for (std::size_t k = 0; k < tl.size(); ++k)
    if (yl[k] >= 0.99 * y_release) {
      r.retardation_cycles = std::uint64_t(tl[k]);
      break;
    }
  for (std::size_t k = 0; k < tr.size(); ++k)
    if (yr[k] - y_final <= 0.01 * (y_release - y_final)) {
      r.relaxation_cycles = std::uint64_t(tr[k]);
      break;
    }
  r.permanent_deformation = y_final / y_release;
  return r;
}

}  // namespace tsg
