#include "session/scene_run.h"

#include <algorithm>
#include <cstdint>
#include <functional>

namespace tsg {

SceneRun::SceneRun(const Scene& scene, std::unique_ptr<Backend> backend, std::uint64_t first_cycle)
    : scene_(scene), sim_(std::cref(scene.system), std::move(backend), scene.environment) {
  sim_.start_at(first_cycle);
  for (const ShapeTrigger& t : scene.triggers)  // in cycle order: the last one before wins
    if (t.cycle < first_cycle) tsg::set_shape(sim_, scene_, t.object, t.shape);
  for (std::uint32_t i = 0; i < scene.loads.size(); ++i)
    if (!(scene.loads[i] == Vec3d{})) sim_.set_force(i, scene.loads[i]);
  for (const SceneTrap& t : scene.traps)
    trap_handles_.push_back(sim_.add_trap(t.node, t.target, t.stiffness));
}

void set_shape(Simulation& sim, const Scene& scene, const std::string& object,
               const std::string& shape) {
  bool found = false;
  for (const SceneObject& o : scene.objects) {
    if (o.name != object) continue;
    const std::optional<std::vector<double>> rest = scene.shape(o, shape);
    if (!rest) throw ParameterError("object '" + object + "' has no shape '" + shape + "'");
    sim.set_rest_lengths(o.nodes.first_spring, *rest);
    found = true;
  }
  if (!found) throw ParameterError("no object is named '" + object + "'");
}

void SceneRun::set_shape(const std::string& object, const std::string& shape) {
  tsg::set_shape(sim_, scene_, object, shape);
}

RunReport SceneRun::advance(std::uint64_t cycles) {
  RunReport total;
  const std::uint64_t end = sim_.cycle() + cycles;
  while (true) {
    const auto& triggers = scene_.triggers;
    while (next_trigger_ < triggers.size() && triggers[next_trigger_].cycle <= sim_.cycle()) {
      if (triggers[next_trigger_].cycle == sim_.cycle())
        set_shape(triggers[next_trigger_].object, triggers[next_trigger_].shape);
      ++next_trigger_;
    }
    std::uint64_t stop = end;
    for (std::size_t k = 0; k < scene_.traps.size(); ++k) {
      const std::uint64_t release = scene_.traps[k].release_cycle;
      if (release == 0 || trap_handles_[k] == SIZE_MAX) continue;
      if (release <= sim_.cycle()) {
        sim_.remove_trap(trap_handles_[k]);
        trap_handles_[k] = SIZE_MAX;
      } else {
        stop = std::min(stop, release);
      }
    }
    if (sim_.cycle() >= end) break;
    if (next_trigger_ < triggers.size()) stop = std::min(stop, triggers[next_trigger_].cycle);
    const RunReport r = sim_.run(stop - sim_.cycle());
    total.cycles += r.cycles;
    total.contacts += r.contacts;
    total.capped_contacts += r.capped_contacts;
    total.neighbour_list_builds += r.neighbour_list_builds;
  }
  return total;
}

}  // namespace tsg
