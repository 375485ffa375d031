// The overdamped dynamics' checks against physics (docs/model.md, docs/validation.md): a free
// bead's diffusion (Stokes-Einstein), a clamped filament's end fluctuation (equipartition)
// and its relaxation after release (the first mode's time). Each builds its system in the thesis's
// microtubule units, runs it on the backend it is given and returns measured beside expected,
// in SI.
#pragma once

#include <cstdint>

#include "core/backend.h"
#include "core/environment.h"
#include "model/tensegrity.h"

namespace tsg {

// The liquid: viscosity (Pa s) and temperature (K) of an overdamped environment, implicitness.
Environment liquid(double viscosity, double kelvin, double implicitness = 0.5);

struct Diffusion {
  double measured_m2_per_s = 0, expected_m2_per_s = 0;  // expected kT / (6 pi eta a)
  std::uint64_t samples = 0;                            // squared displacements averaged
};
// `beads` particles of radius 0.5 (12 nm) far apart, `steps` steps of `time_step` seconds.
Diffusion bead_diffusion(const BackendFactory& backend, const Environment& env, std::uint32_t beads,
                         std::uint32_t steps, double time_step);

// A filament clamped at its first anchor set and what linear theory says of it.
struct ClampedFilament {
  double length_m = 0;    // first to last particle
  double compliance = 0;  // end deflection per force on the last particle, m/N
  double ei_n_m2 = 0;     // Eq. 25 from it
  double zeta_pa_s = 0;   // the particles' drag per length
  double tau1_s = 0;      // zeta L^4 / (EI beta_1^4), beta_1 = 1.8751
};
ClampedFilament clamped_filament(const TensegrityParams& p, const Environment& env);

struct EndFluctuation {
  ClampedFilament filament;
  double time_step_s = 0, kT_j = 0;
  double measured_m2 = 0, expected_m2 = 0;  // <y^2> per direction; kT x compliance
  double mean_strain = 0;                   // |length / rest - 1| over springs and samples
  std::uint64_t steps = 0;
};
// At `env`'s temperature (or, when `rms_fraction` > 0, at the temperature that makes the end's
// rms deflection that fraction of L) with dt = tau_1 / steps_per_tau.
EndFluctuation end_fluctuation(const BackendFactory& backend, const TensegrityParams& p,
                               Environment env, std::uint32_t steps, double steps_per_tau,
                               double rms_fraction = 0);

struct Relaxation {
  ClampedFilament filament;
  double measured_tau_s = 0;  // fitted to ln y(L) over [tau_1, 3 tau_1]
};
// Bent by an end load to y(L) = 1 % of L and released (no thermal forces), dt = tau_1 / 100.
Relaxation released_cantilever(const BackendFactory& backend, const TensegrityParams& p,
                               Environment env);

}  // namespace tsg
