#include "measure/parity.h"

#include <algorithm>

#include "core/simulation.h"

namespace tsg {

double backend_divergence(const System& system, const Environment& env, std::uint64_t cycles,
                          std::unique_ptr<Backend> a, std::unique_ptr<Backend> b) {
  Simulation first(system, std::move(a), env), second(system, std::move(b), env);
  first.run(cycles);
  second.run(cycles);
  const NodeState x = first.state(), y = second.state();
  double d = 0;
  for (std::size_t i = 0; i < x.position.size(); ++i)
    d = std::max(d, norm(x.position[i] - y.position[i]));
  return d;
}

}  // namespace tsg
