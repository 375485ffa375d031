// A scene on a backend: the simulation with the scene's loads, advanced so that each shape
// trigger fires at its cycle; shapes can also be switched by command while it runs.
#pragma once

#include <memory>
#include <string>

#include "core/simulation.h"
#include "scene/scene.h"

namespace tsg {

// Gives every object named `object` the rest lengths of its shape `shape` from the next cycle
// (triggers, the network's tsg/shape). Throws ParameterError naming what is not there.
void set_shape(Simulation& sim, const Scene& scene, const std::string& object,
               const std::string& shape);

class SceneRun {
 public:
  // first_cycle > 0: going on from a restart file at that cycle (the scene's system holding its
  // state): the shapes that triggers before it gave are taken at once.
  SceneRun(const Scene& scene, std::unique_ptr<Backend> backend, std::uint64_t first_cycle = 0);

  Simulation& simulation() { return sim_; }
  const Scene& scene() const { return scene_; }
  // Runs `cycles` cycles; a trigger for cycle c takes effect before cycle c runs, and so does
  // the release of a trap at cycle c.
  RunReport advance(std::uint64_t cycles);
  // Every object named `object` takes the rest lengths of `shape` from the next cycle.
  // Throws ParameterError for an unknown object or shape.
  void set_shape(const std::string& object, const std::string& shape);

 private:
  const Scene& scene_;
  Simulation sim_;
  std::size_t next_trigger_ = 0;
  std::vector<std::size_t> trap_handles_;  // per scene trap, in the simulation
};

}  // namespace tsg
