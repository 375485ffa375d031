// The overdamped dynamics' checks against physics (docs/model.md, docs/validation.md): a free
// bead's diffusion (Stokes-Einstein), a clamped filament's end fluctuation (equipartition),
// its relaxation after release (the first mode's time) and a free filament's tangent
// correlation (the persistence length EI / kT). Each builds its system in the thesis's
// microtubule units, runs it on the backend it is given and returns measured beside expected,
// in SI.
#pragma once

#include <cstdint>
#include <vector>

#include "core/backend.h"
#include "core/environment.h"
#include "core/units.h"
#include "core/vec3.h"
#include "model/object.h"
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

// The first mode's time of a beam of drag per length zeta: zeta L^4 / (EI beta^4), beta the
// mode's root (clamped-free 1.8751, free-free 4.7300). Any consistent units.
inline constexpr double beta_clamped = 1.8751040687;
inline constexpr double beta_free = 4.7300407449;
double first_mode_time(double zeta, double length, double ei, double beta);

// The axis of a tensegrity filament (docs/model.md, the free filament's thermal shapes): along
// its particles it is not a worm-like chain, each particle jiggling about its anchor frame.
// The centroids of each section's particles, in chain order (a section: the particles between
// two anchor sets). Not the anchor sets' centroids: the particles carry the drag and the noise
// and every section is wired alike, while the anchors only follow their springs and the end
// sets join one section (measured on the same runs: Lp 1.5-4 % above the sections').
std::vector<Vec3d> section_centroids(const std::vector<Vec3d>& position, const ObjectNodes& f);

// <t_k . t_{k+s}> over the unit tangents t_k = (c_{k+1} - c_k) / |c_{k+1} - c_k| of axes c
// (one filament per `add`, all of the same number of points), for every separation s in
// segments (s = 0 ... points - 2).
class TangentCorrelation {
 public:
  void add(const std::vector<Vec3d>& axis);
  std::vector<double> mean() const;             // C(s), s = 0 ... (1 at s = 0)
  std::uint64_t axes() const { return axes_; }  // filaments x times added
  void merge(const TangentCorrelation& other);

 private:
  std::vector<double> sum_;
  std::vector<std::uint64_t> pairs_;
  std::uint64_t axes_ = 0;
};

// The persistence length from C(s) at separations s x `spacing`: ln C(s) = ln A - s / Lp fitted
// by least squares (see thermal.cpp for which separations and why the intercept is free).
struct PersistenceFit {
  double lp = 0;                      // in the units of spacing
  double amplitude = 0;               // A
  std::uint32_t first = 0, last = 0;  // separations fitted (in segments)
};
PersistenceFit fit_persistence_length(const std::vector<double>& correlation, double spacing);

// A free filament of these parameters in the overdamped dynamics (overdamped_params) and what
// linear theory says of it.
struct FreeFilament {
  double length_m = 0;  // first to last particle
  // The static EI of the thesis's protocol (the last section pushed, as calibrate and a scene's
  // `ei` take it): the bulk's. The clamped checks' EI (the last particle pushed) adds that
  // particle's own compliance to the bending: 7 % lower for default springs and for the real
  // microtubule.
  double ei_n_m2 = 0;
  double zeta_pa_s = 0;   // the particles' drag per length
  double tau_free_s = 0;  // zeta L^4 / (EI beta_free^4)
};
// In `units` (a scene's; the thesis's microtubule units unless given).
FreeFilament free_filament(const TensegrityParams& p, const Environment& env,
                           const Units& units = microtubule_units());

struct FreeFilamentShapes {
  FreeFilament filament;
  double time_step_s = 0, kT_j = 0;
  double measured_lp_m = 0, expected_lp_m = 0;  // fitted; EI / kT
  double lp_error_m = 0;  // standard error of measured_lp_m from independent blocks of samples
  double amplitude = 0;   // the fit's C(0) extrapolated from the separations fitted
  double segment_m = 0;   // the axis's point spacing at rest (a section)
  std::uint32_t first_fitted = 0, last_fitted = 0;  // separations fitted, in segments
  std::vector<double> correlation;                  // C(s), s = 0, 1, ... segments
  std::uint64_t samples = 0;                        // shapes averaged
  std::uint64_t steps = 0;                          // after the equilibration
  std::uint64_t equilibration_steps = 0, steps_between_samples = 0;
};
// A free filament (no node fixed) in `env`, straight at the start: equilibrated for
// `equilibration_tau` free first-mode times, then `samples` shapes, one every
// `sample_every_tau` of them, with dt = tau_free / steps_per_tau. At `env`'s temperature or,
// when `lp_over_length` > 0, at the one that makes EI / kT that multiple of L.
struct FreeFilamentRun {
  std::uint32_t samples = 1000;
  double steps_per_tau = 10;
  double sample_every_tau = 0.5;
  double equilibration_tau = 5;
  double lp_over_length = 0;
};
FreeFilamentShapes free_filament_shapes(const BackendFactory& backend, const TensegrityParams& p,
                                        Environment env, const FreeFilamentRun& run);

}  // namespace tsg
