#include "scene/step_advice.h"

#include <algorithm>
#include <set>

#include <cstdio>

#include "core/error.h"
#include "measure/thermal.h"

namespace tsg {
namespace {

std::string two_digits(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2g", v);
  return buf;
}

}  // namespace

std::string time_step_advice(const Scene& scene) {
  const Environment& env = scene.environment;
  if (!env.overdamped() || !(env.temperature_kelvin > 0)) return "";
  const auto fixed = [&](std::uint32_t i) { return scene.system.nodes.fixed[i] != 0; };
  std::set<std::string> checked;  // copies of one placement share their name and parameters
  for (const SceneObject& o : scene.objects) {
    if (o.type != "tensegrity" || !checked.insert(o.name).second) continue;
    bool clamped = std::any_of(o.nodes.particles.begin(), o.nodes.particles.end(), fixed);
    for (const auto& set : o.nodes.anchor_sets)
      clamped = clamped || std::any_of(set.begin(), set.end(), fixed);
    if (clamped) continue;
    const double tau = free_filament(o.params, env, scene.units).tau_free_s;
    const FreeModeLimit limit = free_mode_limit(env.newton_iterations, env.implicitness);
    if (env.time_step <= tau / limit.steps) continue;
    return "time_step = " + number(env.time_step) + " s is " + two_digits(env.time_step / tau) +
           " first-mode times of the free filament '" + o.name + "' (" + two_digits(tau) +
           " s): its thermal bending is biased at such steps (docs/model.md, free filaments "
           "need shorter steps); " +
           two_digits(tau / limit.steps) + " s or less keeps its Lp within " + limit.within +
           (env.newton_iterations == 0
                ? " (or newton_iterations = 1 up to " +
                      two_digits(tau / free_mode_limit(1, env.implicitness).steps) + " s)"
                : std::string());
  }
  return "";
}

}  // namespace tsg
