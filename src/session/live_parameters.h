// Live parameter control: what a front-end (the viewer's panel, VR, a network client) changes
// while the simulation runs, as plain functions on an idle Simulation so that every front-end
// and the tests take the same path: a tensegrity object's spring constants
// (Simulation::set_spring_constants, between two cycles, no restart) and what a set of
// parameters implies: EI from the static solve (measure/bend.h) and the stiffest mode against
// the stability limit of the update (measure/linear.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/simulation.h"
#include "core/units.h"
#include "model/tensegrity.h"
#include "scene/scene.h"

namespace tsg {

// A spring constant of the tensegrity table and the spring-end roles that take its value.
struct ObjectParameter {
  const char* name;
  double TensegrityParams::*field;
  std::vector<SpringRole> roles;
};
// The fields of the tensegrity table that change live (spring_roles: k_pp, k_aa, k_ap).
const std::vector<ObjectParameter>& live_parameters();

struct ObjectPrediction {
  double ei_sim = 0, ei_si = 0;  // flexural rigidity, simulation units and N m^2
  double stiffest_mode = 0;      // of the filament clamped at one end
};
ObjectPrediction predict(const TensegrityParams& p, const Units& units);
// Whether the dynamics is stable for these parameters: the thesis's update at the environment's
// drag when the stiffest mode is below the limit; the overdamped dynamics always (its step is
// implicit in the springs).
bool is_stable(const ObjectPrediction& p, const Environment& env);

// Gives `value` to parameter `parameter` of the objects (ids) in the running simulation, from
// the next cycle on, in one pass. Throws ParameterError for a value that is not finite and > 0.
void set_object_parameter(Simulation& sim, const std::vector<std::uint32_t>& objects,
                          const ObjectParameter& parameter, double value);

// The same by name: the live parameter `key` of every tensegrity object named `object` in the
// scene the simulation runs (the network's tsg/set, Python's Simulation.set_parameter). Returns
// the indices into scene.objects it changed; throws ParameterError naming what is not there.
std::vector<std::size_t> set_object_parameter(Simulation& sim, const Scene& scene,
                                              const std::string& object, const std::string& key,
                                              double value);

}  // namespace tsg
