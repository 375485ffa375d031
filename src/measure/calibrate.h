// Calibration: the parameters of a filament whose flexural rigidity is a given EI (SPEC section
// 4), found with the static solve and kept inside the stable region of the update.
#pragma once

#include <string>

#include "core/environment.h"
#include "model/tensegrity.h"

namespace tsg {

struct CalibrateRequest {
  double ei_sim = 0;       // target, simulation units
  TensegrityParams start;  // formation (n_sections, section_length, bridge) and k_pp, k_aa
  bool fix_anchor_distance = false;  // otherwise it is chosen when k_ap alone cannot reach
  bool fix_length = false;  // otherwise longer sections are taken when the target is above the
                            // ceiling of the given length
  // The thesis's update is stable only below a stiffest mode (measure/linear.h); the
  // overdamped dynamics has no such limit: then k_ap alone sets EI, at the given formation.
  bool stability_limited = true;
  double drag = Environment{}.drag;  // the stability limit depends on it
  double margin = 0.9;               // stiffest mode kept below margin x the limit
  double tolerance = 0.005;          // relative error of the static EI
};

struct CalibrateResult {
  TensegrityParams params;
  double ei_sim = 0;          // static solve at params
  double relative_error = 0;  // (ei_sim - target) / target
  double stiffest_mode = 0, limit = 0;
  double ei_min = 0, ei_max = 0;  // the reachable range at this formation
};

// k_ap scales EI exactly (SPEC section 8), so it is set by ratio. Without the stability limit
// that is all (any k_ap > 0 is allowed). With it, when it would leave the
// stable region (or fall below 1e-3) the anchor distance is moved instead, between 0.5 and the
// distance where the profile departs from Eq. 28 by 2 % (beyond it the object no longer bends
// like a beam). A target above what the given length reaches lengthens the sections (unless
// fix_length), up to 200 particles each. Throws ParameterError naming the reachable range when
// the target lies outside.
CalibrateResult calibrate(const CalibrateRequest& request);

// For the overdamped dynamics: the start as overdamped_params makes it, without the stability
// limit (k_ap alone, at the start's formation and anchor distance).
CalibrateResult calibrate_overdamped(const TensegrityParams& start, double ei_sim,
                                     double tolerance = CalibrateRequest{}.tolerance);

// The [[object]] lines a scene uses for these parameters.
std::string toml_snippet(const TensegrityParams& p);

}  // namespace tsg
