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

std::vector<std::size_t> set_object_parameter(Simulation& sim, const Scene& scene,
                                              const std::string& object, const std::string& key,
                                              double value) {
  const ObjectParameter* parameter = nullptr;
  for (const ObjectParameter& p : live_parameters())
    if (key == p.name) parameter = &p;
  if (!parameter) throw ParameterError("'" + key + "' is not a live parameter (k_pp, k_aa, k_ap)");
  std::vector<std::uint32_t> ids;
  std::vector<std::size_t> which;
  for (std::size_t k = 0; k < scene.objects.size(); ++k)
    if (scene.objects[k].name == object && scene.objects[k].type == "tensegrity")
      ids.push_back(scene.objects[k].nodes.id), which.push_back(k);
  if (ids.empty()) throw ParameterError("no tensegrity object named '" + object + "'");
  set_object_parameter(sim, ids, *parameter, value);
  return which;
}

}  // namespace tsg
