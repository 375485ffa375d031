// The mechanics lab's jobs (docs/mechanics.md) as JSON documents: what `tsg bend --json` (and
// creep, calibrate, stability, sweep, fit) writes and what Python's `tensegrity.bend(...)`
// returns, built here once. Quantities are in simulation units with their SI values beside them
// (keys ending _si, _m, _s). A job takes the backends it runs on as a factory: it knows no
// backend names.
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/backend.h"
#include "core/units.h"
#include "measure/calibrate.h"
#include "measure/sweep.h"
#include "model/tensegrity.h"

namespace tsg {

// The cantilever bend: EI_sim (Eq. 25) and EI (Eq. 26), the profile (x, y) against Eq. 28
// (y_eq28); dynamically (the thesis's protocol, then creep's times of the same load), by one
// static solve, or both. The headline result (dynamic when measured) is also at the top level.
struct BendJob {
  TensegrityParams params;
  Units units = microtubule_units();
  std::string method = "dynamic";  // "dynamic", "static" or "both"
  std::optional<double> push;      // force per pushed particle; none: y(L) = 1 % of L
  std::uint32_t pushed = 0;        // end particles pushed; 0: the last section
};
nlohmann::json bend_job(const BendJob& job, const BackendFactory& backend);

// Load, hold, release: both Kelvin-Voigt fits and the series (cycle, time_s, deflection, fit).
nlohmann::json creep_job(const TensegrityParams& params, const Units& units,
                         const BackendFactory& backend);

// Parameters for a target EI (in SI, or simulation units when units.real_time is false and the
// units are the simulation's); `verify` measures the result with a dynamic bend.
struct CalibrateJob {
  CalibrateRequest request;  // request.ei_sim is set from ei
  double ei = 3.7e-24;       // N m^2
  Units units = microtubule_units();
  bool overdamped = false, verify = false;
};
nlohmann::json calibrate_job(const CalibrateJob& job, const BackendFactory& backend);

// The stability map over k_aa (across) x k_ap (down): observed class and predicted limit.
nlohmann::json stability_job(const TensegrityParams& params, const std::vector<double>& k_aa,
                             const std::vector<double>& k_ap, const Units& units,
                             const BackendFactory& backend);

// The parameter study (Fig. 24) with its trend fits and the thesis's findings assessed.
nlohmann::json sweep_job(const SweepPlan& plan, const Units& units);

// Eq. 31's form fitted to the default parameter study.
nlohmann::json fit_job();

// The overdamped dynamics' checks at full size (docs/model.md): a free bead's diffusion, a
// clamped 10 x 10 filament's end fluctuation, a 12 x 10 filament's relaxation after release,
// and the real microtubule (2.4 um, EI 2.2e-23 N m^2, water, 300 K) clamped and free (its Lp).
// `scale` divides the samples (10: a quick look). "checks" lists each one's measured beside
// expected, in SI, with its ratio; `done`, when given, is told each as it is finished.
nlohmann::json thermal_job(const BackendFactory& backend, std::uint32_t scale = 1,
                           const std::function<void(const nlohmann::json&)>& done = {});

}  // namespace tsg
