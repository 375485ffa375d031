// The thesis's parameter study (section 4.6.2, Fig. 24): EI against each object parameter over a
// range around a default, repeated with each other parameter at a modified value, with linear
// and power trend fits. Measured with the static solve (the tests check it against the dynamic
// bend), so a whole study takes a second.
#pragma once

#include <string>
#include <vector>

#include "model/tensegrity.h"

namespace tsg {

// The seven parameters by their scene names.
const std::vector<std::string>& object_parameters();
double get_parameter(const TensegrityParams& p, const std::string& name);
void set_parameter(TensegrityParams& p, const std::string& name, double value);

// A parameter has no effect on a series when EI's relative spread over the swept range
// (max / min - 1) is below 1 %: the lab's own measurement of the same object differs by up to
// 0.74 % between the static solve and the thesis's dynamic bend (docs/validation.md), and
// calibrations stop at 0.5 %, so a smaller change is not one the lab can stand behind. k_pp
// changes EI by 1e-7 relative; the weakest real effect, n_sections, by several per cent.
inline constexpr double no_effect_spread = 0.01;
// A trend is claimed when its fit reaches this R^2 (in log-log for a power law).
inline constexpr double trend_r2 = 0.99;

// What a series shows: no effect (spread below no_effect_spread), a linear or a power trend
// (whichever fits better, when it reaches trend_r2), or none of these (the data alone).
enum class Trend { no_effect, linear, power, none };
const char* to_string(Trend t);  // "no effect", "linear", "power", "none"

struct TrendFit {
  double slope = 0, offset = 0, r2 = 0;                // linear: EI = slope (x + offset)
  double coefficient = 0, exponent = 0, power_r2 = 0;  // power: EI = coefficient x^exponent
  double spread = 0;                                   // max / min - 1 of EI over the range
  Trend trend = Trend::none;
};
TrendFit fit_trends(const std::vector<double>& x, const std::vector<double>& y);

struct SweepSeries {
  std::string parameter;  // the one varied
  std::string modified;   // "" at the defaults, else "name=value" of the other one changed
  std::vector<double> x, ei_sim;
  std::vector<TensegrityParams> params;  // the object of each point
  TrendFit fit;
};

struct SweepPlan {
  TensegrityParams defaults;
  std::vector<std::pair<std::string, std::vector<double>>> ranges;  // parameter -> values
  std::vector<std::pair<std::string, double>> modified;             // parameter -> other value
};
// The plan used by `tsg sweep` (docs/mechanics.md lists it).
SweepPlan default_sweep_plan();

// Every series; combinations the builder refuses (bridge >= n_sections) are left out.
std::vector<SweepSeries> run_sweep(const SweepPlan& plan);

// Whether each of the thesis's findings holds on these series, one sentence each.
std::vector<std::string> assess_findings(const std::vector<SweepSeries>& series);

}  // namespace tsg
