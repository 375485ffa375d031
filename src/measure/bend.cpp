#include "measure/bend.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/simulation.h"
#include "measure/linear.h"

namespace tsg {
namespace {

// EI and the profile error from the particles' deflections.
void analyse(const Cantilever& c, const std::vector<Vec3d>& position, BendResult& r) {
  const std::vector<std::uint32_t>& p = c.object.particles;
  r.x.clear();
  r.y.clear();
  for (std::uint32_t i : p) {
    r.x.push_back(c.system.nodes.position[i].x);
    r.y.push_back(position[i].y - c.system.nodes.position[i].y);
  }
  const double L = c.length, yL = r.y.back();
  r.deflection_end = yL;
  const double force = double(c.pushed) * c.push;
  r.ei_sim = cantilever_ei(force, L, yL);
  r.profile_max_error = 0;
  for (std::size_t k = 0; k < r.x.size(); ++k) {
    const double beam = cantilever_deflection(force, L, r.ei_sim, r.x[k]);
    r.profile_max_error = std::max(r.profile_max_error, std::abs(r.y[k] - beam) / std::abs(yL));
  }
}

}  // namespace

double cantilever_ei(double force, double length, double deflection_end) {
  return force * length * length * length / (3.0 * deflection_end);
}

double cantilever_deflection(double force, double length, double ei, double x) {
  const double s = x / length;
  return force * length * length * length / (6.0 * ei) * (3 * s * s - s * s * s);
}

Cantilever make_cantilever(const TensegrityParams& p, std::uint32_t pushed, double push) {
  require_positive("bend: push", push);
  Cantilever c;
  c.object = add_tensegrity(c.system, p, CentreLine::straight({}, {1, 0, 0}), 0);
  for (std::uint32_t a : c.object.anchor_sets.front()) c.system.nodes.fixed[a] = 1;
  c.pushed = pushed ? pushed : p.section_length;
  if (c.pushed > c.object.particles.size())
    throw ParameterError("bend: cannot push " + std::to_string(c.pushed) + " end particles of " +
                         std::to_string(c.object.particles.size()));
  c.push = push;
  c.length = tensegrity_length(p);
  return c;
}

Cantilever make_small_deflection_cantilever(const TensegrityParams& p, std::uint32_t pushed,
                                            double ratio) {
  const Cantilever trial = make_cantilever(p, pushed, 1e-5);  // the response is linear
  return make_cantilever(p, pushed,
                         1e-5 * ratio * trial.length / bend_static(trial).deflection_end);
}

BendResult bend_dynamic(const Cantilever& c, std::unique_ptr<Backend> backend,
                        std::uint64_t max_cycles, std::uint64_t window, double tolerance) {
  Environment env;
  Simulation sim(c.system, std::move(backend), env);
  const auto& p = c.object.particles;
  for (std::size_t k = p.size() - c.pushed; k < p.size(); ++k) sim.set_force(p[k], {0, c.push, 0});
  BendResult r;
  r.method = "dynamic";
  // The creep approaches y(L) exponentially: successive changes over a window shrink by
  // q = exp(-window / tau), so the creep still to come is change q / (1 - q).
  double last = 0, last_change = 0;
  while (sim.cycle() < max_cycles) {
    sim.run(window);
    const double y = sim.state().position[p.back()].y - c.system.nodes.position[p.back()].y;
    const double change = y - last;
    if (y > 0 && change > 0 && last_change > 0 && change < last_change) {
      const double q = change / last_change;
      r.remaining_creep = change * q / (1 - q) / y;
      if (r.remaining_creep < tolerance) {
        r.converged = true;
        break;
      }
    }
    last = y;
    last_change = change;
  }
  r.cycles = sim.cycle();
  analyse(c, sim.state().position, r);
  return r;
}

BendResult bend_static(const Cantilever& c) {
  std::vector<Vec3d> force(c.system.nodes.size());
  const auto& p = c.object.particles;
  for (std::size_t k = p.size() - c.pushed; k < p.size(); ++k) force[p[k]] = {0, c.push, 0};
  const std::vector<Vec3d> u = static_displacement(c.system, force);
  std::vector<Vec3d> position = c.system.nodes.position;
  for (std::size_t i = 0; i < position.size(); ++i) position[i] += u[i];
  BendResult r;
  r.method = "static";
  r.converged = true;
  analyse(c, position, r);
  return r;
}

}  // namespace tsg
