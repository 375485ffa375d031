#include "measure/baseline.h"

#include "core/simulation.h"
#include "model/spring_compound.h"

namespace tsg {

double compound_deflection(std::unique_ptr<Backend> backend, std::uint32_t n, double push,
                           std::uint32_t clamped, std::uint32_t pushed, std::uint64_t cycles) {
  System s;
  const ObjectNodes obj = add_spring_compound(s, lattice_points({n, 1, 1}, 1.0), 2.5, 0.1, 0.5, 0);
  for (std::uint32_t i = 0; i < clamped; ++i) s.nodes.fixed[obj.particles[i]] = 1;
  Environment env;
  Simulation sim(s, std::move(backend), env);
  for (std::size_t i = n - pushed; i < n; ++i) sim.set_force(obj.particles[i], {0, push, 0});
  sim.run(cycles);
  return sim.state().position[obj.particles.back()].y;
}

}  // namespace tsg
