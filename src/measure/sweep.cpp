#include "measure/sweep.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "measure/bend.h"

namespace tsg {

const std::vector<std::string>& object_parameters() {
  static const std::vector<std::string> names = {
      "k_pp", "k_aa", "k_ap", "anchor_distance", "n_sections", "section_length", "bridge"};
  return names;
}

double get_parameter(const TensegrityParams& p, const std::string& n) {
  if (n == "k_pp") return p.k_pp;
  if (n == "k_aa") return p.k_aa;
  if (n == "k_ap") return p.k_ap;
  if (n == "anchor_distance") return p.anchor_distance;
  if (n == "n_sections") return p.n_sections;
  if (n == "section_length") return p.section_length;
  if (n == "bridge") return p.bridge;
  throw ParameterError("unknown object parameter '" + n + "'");
}

void set_parameter(TensegrityParams& p, const std::string& n, double v) {
  if (n == "k_pp")
    p.k_pp = v;
  else if (n == "k_aa")
    p.k_aa = v;
  else if (n == "k_ap")
    p.k_ap = v;
  else if (n == "anchor_distance")
    p.anchor_distance = v;
  else if (n == "n_sections")
    p.n_sections = std::uint32_t(std::lround(v));
  else if (n == "section_length")
    p.section_length = std::uint32_t(std::lround(v));
  else if (n == "bridge")
    p.bridge = std::uint32_t(std::lround(v));
  else
    throw ParameterError("unknown object parameter '" + n + "'");
}

namespace {

// Least squares line through (x, y) and its coefficient of determination.
void line(const std::vector<double>& x, const std::vector<double>& y, double& slope,
          double& intercept, double& r2) {
  const double n = double(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < x.size(); ++k)
    sx += x[k], sy += y[k], sxx += x[k] * x[k], sxy += x[k] * y[k];
  const double d = n * sxx - sx * sx;
  slope = d != 0 ? (n * sxy - sx * sy) / d : 0;
  intercept = (sy - slope * sx) / n;
  double sse = 0, sst = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double e = y[k] - (slope * x[k] + intercept);
    sse += e * e;
    sst += (y[k] - sy / n) * (y[k] - sy / n);
  }
  r2 = sst > 0 ? 1 - sse / sst : 1;
}

}  // namespace

const char* to_string(Trend t) {
  switch (t) {
    case Trend::no_effect: return "no effect";
    case Trend::linear: return "linear";
    case Trend::power: return "power";
    case Trend::none: break;
  }
  return "none";
}

TrendFit fit_trends(const std::vector<double>& x, const std::vector<double>& y) {
  TrendFit f;
  if (!y.empty()) {
    const auto [lo, hi] = std::minmax_element(y.begin(), y.end());
    f.spread = *lo > 0 ? *hi / *lo - 1 : HUGE_VAL;
  }
  double intercept;
  line(x, y, f.slope, intercept, f.r2);
  f.offset = f.slope != 0 ? intercept / f.slope : 0;
  std::vector<double> lx, ly;
  for (std::size_t k = 0; k < x.size(); ++k)
    if (x[k] > 0 && y[k] > 0) lx.push_back(std::log(x[k])), ly.push_back(std::log(y[k]));
  if (lx.size() >= 2) {
    double log_c;
    line(lx, ly, f.exponent, log_c, f.power_r2);
    f.coefficient = std::exp(log_c);
  }
  if (f.spread < no_effect_spread)
    f.trend = Trend::no_effect;
  else if (std::max(f.r2, f.power_r2) >= trend_r2)
    f.trend = f.r2 >= f.power_r2 ? Trend::linear : Trend::power;
  return f;
}

SweepPlan default_sweep_plan() {
  SweepPlan plan;
  plan.ranges = {
      {"k_pp", {0.05, 0.1, 0.15, 0.2, 0.3}},     {"k_aa", {0.05, 0.1, 0.2, 0.3, 0.5}},
      {"k_ap", {0.02, 0.05, 0.1, 0.2, 0.3}},     {"anchor_distance", {1, 1.5, 2, 3, 4, 6}},
      {"n_sections", {3, 4, 6, 8, 10, 12, 15}},  {"section_length", {3, 4, 6, 8, 10, 12, 15}},
      {"bridge", {0, 1, 2, 3, 4, 5, 6, 7, 8, 9}}};
  plan.modified = {{"k_pp", 0.2},     {"k_aa", 0.3},         {"k_ap", 0.3}, {"anchor_distance", 4},
                   {"n_sections", 6}, {"section_length", 6}, {"bridge", 2}};
  return plan;
}

std::vector<SweepSeries> run_sweep(const SweepPlan& plan) {
  std::vector<SweepSeries> out;
  for (const auto& [name, values] : plan.ranges) {
    std::vector<std::pair<std::string, double>> bases = {{"", 0}};
    for (const auto& m : plan.modified)
      if (m.first != name) bases.push_back(m);
    for (const auto& [other, value] : bases) {
      SweepSeries s;
      s.parameter = name;
      TensegrityParams p = plan.defaults;
      if (!other.empty()) {
        set_parameter(p, other, value);
        char label[64];
        std::snprintf(label, sizeof label, "%s=%g", other.c_str(), value);
        s.modified = label;
      }
      for (double v : values) {
        set_parameter(p, name, v);
        try {
          validate(p);
        } catch (const ParameterError&) {
          continue;  // e.g. bridge >= n_sections
        }
        s.x.push_back(v);
        s.params.push_back(p);
        s.ei_sim.push_back(bend_static(make_cantilever(p, 0, 1e-5)).ei_sim);
      }
      if (s.x.size() >= 3) {
        s.fit = fit_trends(s.x, s.ei_sim);
        out.push_back(std::move(s));
      }
    }
  }
  return out;
}

std::vector<std::string> assess_findings(const std::vector<SweepSeries>& series) {
  auto of = [&](const std::string& name) {
    std::vector<const SweepSeries*> v;
    for (const SweepSeries& s : series)
      if (s.parameter == name) v.push_back(&s);
    return v;
  };
  auto fmt = [](const char* f, double a, double b = 0, double c = 0) {
    char buf[400];
    std::snprintf(buf, sizeof buf, f, a, b, c);
    return std::string(buf);
  };
  std::vector<std::string> out;
  double spread = 0;  // k_pp: largest relative change of EI over its range
  for (const SweepSeries* s : of("k_pp")) spread = std::max(spread, s->fit.spread);
  out.push_back(fmt(spread < no_effect_spread
                        ? "k_pp has no significant effect: CONFIRMED (EI changes by at "
                          "most %.2g %% over k_pp 0.05-0.3, below %.0f %%)"
                        : "k_pp has no significant effect: REFUTED (EI changes by %.2g %%, "
                          "not below %.0f %%)",
                    100 * spread, 100 * no_effect_spread));
  for (const char* name : {"k_aa", "k_ap", "n_sections"}) {
    double worst = 1, offset = 0;
    for (const SweepSeries* s : of(name)) {
      if (s->fit.r2 < worst) worst = s->fit.r2;
      if (s->modified.empty()) offset = s->fit.offset;
    }
    out.push_back(std::string(name) + fmt(worst > trend_r2
                                              ? " is linear in EI: CONFIRMED (lowest R^2 "
                                                "%.4f; at the defaults EI ~ x + %.3g)"
                                              : " is linear in EI: REFUTED (lowest R^2 "
                                                "%.4f; at the defaults EI ~ x + %.3g)",
                                          worst, offset));
  }
  for (const char* name : {"anchor_distance", "section_length"}) {
    double worst = 1, lo = 1e9, hi = -1e9;
    for (const SweepSeries* s : of(name)) {
      worst = std::min(worst, s->fit.power_r2);
      lo = std::min(lo, s->fit.exponent);
      hi = std::max(hi, s->fit.exponent);
    }
    out.push_back(std::string(name) +
                  fmt(worst > trend_r2 ? " follows a power law: CONFIRMED (exponents %.2f to %.2f, "
                                         "lowest R^2 in log-log %.4f)"
                                       : " follows a power law: REFUTED (exponents %.2f to %.2f, "
                                         "lowest R^2 in log-log %.4f)",
                      lo, hi, worst));
  }
  for (const SweepSeries* s : of("bridge")) {
    if (!s->modified.empty() && s->modified.rfind("n_sections", 0) != 0) continue;
    const std::size_t best = std::size_t(std::max_element(s->ei_sim.begin(), s->ei_sim.end()) -
                                         s->ei_sim.begin());
    const double sections = s->modified.empty() ? 10.0 : std::stod(s->modified.substr(11));
    out.push_back(
        fmt("bridge: EI peaks at bridge %.0f for n_sections %.0f (thesis: about "
            "n_sections / 3 = %.1f)",
            s->x[best], sections, sections / 3));
  }
  return out;
}

}  // namespace tsg
