#include "measure/stability.h"

#include <cmath>

#include "core/error.h"
#include "core/simulation.h"
#include "measure/bend.h"
#include "measure/linear.h"

namespace tsg {

const char* to_string(Stability s) {
  switch (s) {
    case Stability::stable: return "stable";
    case Stability::vibrating: return "vibrating";
    case Stability::broken: return "break";
  }
  return "?";
}

StabilityCell classify_stability(TensegrityParams p, std::unique_ptr<Backend> backend,
                                 std::uint64_t cycles) {
  StabilityCell cell;
  cell.k_aa = p.k_aa;
  cell.k_ap = p.k_ap;
  const Cantilever c = make_cantilever(p, 0, 1e-4);
  Environment env;
  cell.stiffest_mode = stiffest_mode(c.system);
  cell.limit = stability_limit(env.drag);
  Simulation sim(c.system, std::move(backend), env);
  const auto& nodes = c.object.particles;
  for (std::size_t k = nodes.size() - c.pushed; k < nodes.size(); ++k)
    sim.set_force(nodes[k], {0, c.push, 0});
  auto runaway = [&] {
    const NodeState s = sim.state();
    for (std::size_t i = 0; i < s.position.size(); ++i)
      if (norm(s.position[i] - c.system.nodes.position[i]) > c.length) return true;
    return false;
  };
  auto kinetic = [&] {
    double e = 0;
    for (const Vec3d& v : sim.state().velocity) e += 0.5 * dot(v, v);
    return e;
  };
  try {
    sim.run(cycles);
    if (runaway()) {
      cell.observed = Stability::broken;
      return cell;
    }
    sim.clear_forces();
    double early = 0, late = 0;
    const std::uint64_t quarter = cycles / 4, step = std::max<std::uint64_t>(quarter / 50, 1);
    for (std::uint64_t t = 0; t < cycles; t += step) {
      sim.run(step);
      if (t < quarter) early += kinetic();
      if (t >= cycles - quarter) late += kinetic();
    }
    if (runaway()) {
      cell.observed = Stability::broken;
      return cell;
    }
    cell.energy_ratio = early > 0 ? late / early : 0;
    cell.observed = cell.energy_ratio > 0.5 ? Stability::vibrating : Stability::stable;
  } catch (const NumericalError&) {
    cell.observed = Stability::broken;
  }
  return cell;
}

StabilityMap stability_map(const TensegrityParams& p, const std::vector<double>& k_aa,
                           const std::vector<double>& k_ap, const BackendFactory& backend,
                           std::uint64_t cycles) {
  StabilityMap map{k_aa, k_ap, {}, 0};
  for (double ap : k_ap)
    for (double aa : k_aa) {
      TensegrityParams q = p;
      q.k_aa = aa, q.k_ap = ap;
      map.cells.push_back(classify_stability(q, backend(), cycles));
      map.disagreements += map.cells.back().disagrees();
    }
  return map;
}

}  // namespace tsg
