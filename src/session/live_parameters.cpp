#include "session/live_parameters.h"

#include "core/error.h"
#include "measure/bend.h"
#include "measure/linear.h"

namespace tsg {

const std::vector<ObjectParameter>& live_parameters() {
  static const std::vector<ObjectParameter> live = [] {
    std::vector<ObjectParameter> out;
    for (const Field<TensegrityParams>& f : parameters<TensegrityParams>().fields)
      if (const std::vector<SpringRole> roles = spring_roles(f.key); !roles.empty())
        out.push_back({f.key, std::get<double TensegrityParams::*>(f.member), roles});
    return out;
  }();
  return live;
}

ObjectPrediction predict(const TensegrityParams& p, const Units& units) {
  ObjectPrediction r;
  r.ei_sim = bend_static(make_small_deflection_cantilever(p)).ei_sim;
  r.ei_si = units.flexural_rigidity_si(r.ei_sim);
  r.stiffest_mode = stiffest_mode(make_cantilever(p, 0, 1e-4).system);
  return r;
}

bool is_stable(const ObjectPrediction& p, const Environment& env) {
  return env.overdamped() || p.stiffest_mode < stability_limit(env.drag);
}

void set_object_parameter(Simulation& sim, const std::vector<std::uint32_t>& objects,
                          const ObjectParameter& parameter, double value) {
  require_positive(parameter.name, value);
  sim.set_spring_constants(objects, parameter.roles, value);
}

}  // namespace tsg
