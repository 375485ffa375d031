// A fitting function of the thesis's form (Eq. 31) for EI_sim over the object parameters:
//   EI = c0 (k_aa + c1) k_ap a^c2 (n_sections + c3) section_length^c4 (bridge + c5)
// fitted by least squares on log EI (variable projection: c0, c2, c4 solved exactly for each
// c1, c3, c5, which a Nelder-Mead search sets).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "measure/sweep.h"
#include "model/tensegrity.h"

namespace tsg {

struct EiFunction {
  std::array<double, 6> c{};
  double operator()(const TensegrityParams& p) const;
};

struct FitReport {
  EiFunction f;
  std::size_t fitted = 0, held_out = 0;
  double rms_log_error = 0;                                // on the fitted points
  double held_out_mean_error = 0, held_out_max_error = 0;  // relative, on the points left out
  // Every point in the order given: measured, the fitted function's value, whether left out.
  struct Point {
    double measured = 0, predicted = 0;
    bool held_out = false;
  };
  std::vector<Point> points;
};

// Fits to every point but each `hold_every`-th, which measures the prediction error.
FitReport fit_ei_function(const std::vector<TensegrityParams>& params,
                          const std::vector<double>& ei_sim, std::size_t hold_every = 4);

// The fit to a parameter study's points on the rising side of the bridge curve (bridge <= 3):
// Eq. 31's factor (bridge + c5) cannot follow the fall beyond n_sections / 3.
FitReport fit_ei_to_study(const std::vector<SweepSeries>& series);

}  // namespace tsg
