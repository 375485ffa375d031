// Whether a scene's overdamped time step is short enough for the thermal bending of its free
// tensegrity filaments (docs/model.md, "Free filaments need shorter steps": at a sixth of a
// free filament's first-mode time its Lp is within 2 % of EI / kT, at 1.6 times it 63 % off;
// with one Newton iteration a step, within 4 % at half of it, within 3 % at one first-mode
// time where the implicitness is 0.55).
#pragma once

#include <string>

#include "scene/scene.h"

namespace tsg {

// The longest step, as a fraction 1 / steps of the free first-mode time, that keeps Lp within
// `within` (measured on the 128-microtubule swarm: docs/model.md): without Newton's iterations,
// with them at theta = 1/2, and with them at theta = 0.55, which damps the ringing of the stiff
// modes that 1/2 leaves. Measured at theta = 1/2 and 0.55 only: any other theta is given 1/2's.
struct FreeModeLimit {
  double steps;
  const char* within;
};
inline FreeModeLimit free_mode_limit(std::uint32_t newton_iterations, double implicitness) {
  if (newton_iterations == 0) return {6, "2 %"};
  if (implicitness > 0.545 && implicitness < 0.555) return {1, "3 %"};
  return {2, "4 %"};
}

// A sentence naming the free filament whose first mode the step does not resolve (the first
// such, in the scene's order), its first-mode time and the step that would; empty where the
// step is short enough, the dynamics is the thesis's, or nothing is thermal. Filaments with a
// fixed node are clamped (their first mode is 40 times slower) and not checked.
std::string time_step_advice(const Scene& scene);

}  // namespace tsg
