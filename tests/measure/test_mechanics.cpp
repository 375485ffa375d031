// Creep and recovery, calibration and stability against the acceptance of the mechanics issue
// (small sizes; docs/mechanics.md has the full figures).
#include <gtest/gtest.h>

#include "backends/registry.h"
#include "core/error.h"
#include "core/units.h"
#include "measure/calibrate.h"
#include "measure/creep.h"
#include "measure/fit.h"
#include "measure/linear.h"
#include "measure/parity.h"
#include "measure/stability.h"
#include "measure/sweep.h"
#include "model/chain_swarm.h"

namespace tsg::test {
namespace {

TEST(Creep, KelvinVoigtBothWaysLongerObjectsSlowerNoPermanentSet) {
  std::uint64_t previous = 0;
  for (std::uint32_t sections : {4u, 6u, 8u}) {
    TensegrityParams p;
    p.n_sections = sections;
    p.section_length = 5;
    const CreepResult r = creep(make_cantilever(p, 0, 1e-5), make_backend("cpu"));
    std::printf(
        "%u sections: tau %.0f / %.0f cycles, R^2 %.4f / %.4f, retardation %llu, "
        "permanent %.2e\n",
        sections, r.load.tau, r.recovery.tau, r.load.r2, r.recovery.r2,
        (unsigned long long)r.retardation_cycles, r.permanent_deformation);
    EXPECT_TRUE(r.converged);
    EXPECT_GE(r.load.r2, 0.95);  // the bound; measured >= 0.998
    EXPECT_GE(r.recovery.r2, 0.95);
    EXPECT_LT(std::abs(r.permanent_deformation), 0.01);
    EXPECT_NEAR(r.load.tau / r.recovery.tau, 1.0, 0.1);  // one solid, both ways
    EXPECT_GT(r.retardation_cycles, previous);           // longer objects take longer
    previous = r.retardation_cycles;
    // The fitted curves follow the samples: the load's up to the release, the recovery's after.
    const std::vector<double> fit = fitted_deflection(r);
    ASSERT_EQ(fit.size(), r.deflection.size());
    double worst = 0, peak = 0;
    for (std::size_t k = 0; k < fit.size(); ++k) {
      worst = std::max(worst, std::abs(fit[k] - r.deflection[k]));
      peak = std::max(peak, r.deflection[k]);
    }
    EXPECT_LT(worst, 0.1 * peak);
    EXPECT_EQ(fit.front(), 0);
  }
}

TEST(Creep, FitRecoversAKnownExponential) {
  std::vector<double> t, rise, fall;
  for (int k = 0; k <= 100; ++k) {
    t.push_back(50.0 * k);
    rise.push_back(2.5 * (1 - std::exp(-t.back() / 700.0)));
    fall.push_back(1.5 * std::exp(-t.back() / 300.0));
  }
  const ExponentialFit a = fit_exponential(t, rise, true), b = fit_exponential(t, fall, false);
  EXPECT_NEAR(a.tau, 700, 1e-3);
  EXPECT_NEAR(a.amplitude, 2.5, 1e-6);
  EXPECT_NEAR(b.tau, 300, 1e-3);
  EXPECT_NEAR(b.r2, 1.0, 1e-9);
}

// Five targets across [1e-25, 1e-21] N m^2 (the range), each measured by the dynamic
// bend: within 1 % (the bound; the static result is within 0.5 % by construction).
// Above 6.6e-25 the default 10 x 10 formation is too short, and calibration lengthens the
// sections.
TEST(Calibrate, ReachesTargetsAsMeasuredDynamically) {
  const Units u = microtubule_units();
  for (double ei : {1e-25, 1e-24, 1e-23, 1e-22, 1e-21}) {
    CalibrateRequest q;
    q.ei_sim = ei / u.flexural_rigidity_si(1.0);
    const CalibrateResult r = calibrate(q);
    EXPECT_LT(std::abs(r.relative_error), 0.005);
    EXPECT_LT(r.stiffest_mode, r.limit);
    const BendResult d = bend_dynamic(make_small_deflection_cantilever(r.params),
                                      make_backend("cpu"));
    std::printf(
        "EI %.1e N m^2: section_length %u, k_ap %.4g, anchor distance %.4g; dynamic "
        "error %+.3f %%\n",
        ei, r.params.section_length, r.params.k_ap, r.params.anchor_distance,
        100 * (d.ei_sim / q.ei_sim - 1));
    EXPECT_NEAR(d.ei_sim / q.ei_sim, 1.0, 0.01) << ei;
  }
}

TEST(Calibrate, StableSpanCoversFourOrdersAndOutsideIsExplained) {
  CalibrateRequest q;
  q.fix_length = true;
  q.ei_sim = 100;
  const CalibrateResult r = calibrate(q);
  EXPECT_GT(r.ei_max / r.ei_min, 1e4);
  q.ei_sim = 1e9;
  try {
    calibrate(q);
    FAIL() << "an unreachable target was accepted";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("outside what this formation reaches"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find(number(r.ei_max)), std::string::npos) << e.what();
  }
  q.ei_sim = -1;
  EXPECT_THROW(calibrate(q), ParameterError);
  // Far beyond even the longest sections (the length free): refused before they are measured.
  q.fix_length = false;
  q.ei_sim = 1e30;
  try {
    calibrate(q);
    FAIL() << "an unreachable target was accepted";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("far beyond"), std::string::npos) << e.what();
  }
}

// The thesis update's bound 2 (2 - d) / (1 - d) on the stiffest mode separates the runs that
// break from the others (SPEC section 8), on both sides of the limit.
TEST(Stability, StiffestModePredictsBreaking) {
  const std::vector<double> kaa = {0.1, 0.8, 1.2}, kap = {0.1, 0.5, 0.6, 1.0};
  int made = 0;
  const StabilityMap map = stability_map({}, kaa, kap, [&] {
    ++made;
    return make_backend("cpu");
  });
  EXPECT_EQ(made, 12) << "a fresh backend per cell";
  ASSERT_EQ(map.cells.size(), 12u);
  int broken = 0;
  for (std::size_t row = 0; row < kap.size(); ++row)
    for (std::size_t column = 0; column < kaa.size(); ++column) {
      const StabilityCell& c = map.cells[row * kaa.size() + column];
      EXPECT_EQ(c.k_aa, kaa[column]);
      EXPECT_EQ(c.k_ap, kap[row]);
      EXPECT_EQ(c.stiffest_mode >= c.limit, c.observed == Stability::broken)
          << "k_aa " << c.k_aa << " k_ap " << c.k_ap << ": mode " << c.stiffest_mode;
      broken += c.observed == Stability::broken;
    }
  EXPECT_EQ(map.disagreements, 0);
  EXPECT_GT(broken, 2);
  EXPECT_LT(broken, 12 - 2);
  EXPECT_NEAR(stability_limit(0.05), 2 * 1.95 / 0.95, 1e-12);
}

}  // namespace
}  // namespace tsg::test

namespace tsg::test {
namespace {

const SweepSeries& at_defaults(const std::vector<SweepSeries>& all, const std::string& name) {
  for (const SweepSeries& s : all)
    if (s.parameter == name && s.modified.empty()) return s;
  throw std::runtime_error("no series for " + name);
}

// The trends SPEC section 8 reports from an independent linear analysis of this wiring; the
// bounds are that analysis's figures with the spread over our modified values.
TEST(Sweep, ReproducesTheTrendsOfTheIndependentAnalysis) {
  const std::vector<SweepSeries> all = run_sweep(default_sweep_plan());
  const SweepSeries& kpp = at_defaults(all, "k_pp");
  EXPECT_LT(*std::max_element(kpp.ei_sim.begin(), kpp.ei_sim.end()) /
                    *std::min_element(kpp.ei_sim.begin(), kpp.ei_sim.end()) -
                1,
            1e-3);
  const SweepSeries& kaa = at_defaults(all, "k_aa");
  EXPECT_GT(kaa.fit.r2, 0.999);
  EXPECT_NEAR(kaa.fit.offset, 0.055, 0.01);  // EI ~ k_aa + 0.055
  const SweepSeries& kap = at_defaults(all, "k_ap");
  EXPECT_NEAR(kap.fit.exponent, 1.0, 1e-6);  // exactly proportional
  EXPECT_NEAR(at_defaults(all, "anchor_distance").fit.exponent, 2.0, 0.15);
  EXPECT_NEAR(at_defaults(all, "section_length").fit.exponent, 2.1, 0.15);
  const SweepSeries& ns = at_defaults(all, "n_sections");
  EXPECT_LT(ns.fit.r2, 0.99);  // not linear: it saturates
  EXPECT_LT(ns.ei_sim.back() / ns.ei_sim.front(), 1.1);
  const SweepSeries& b = at_defaults(all, "bridge");
  const auto peak =
      b.x[std::size_t(std::max_element(b.ei_sim.begin(), b.ei_sim.end()) - b.ei_sim.begin())];
  EXPECT_GE(peak, 3);  // about n_sections / 3 for 10 sections
  EXPECT_LE(peak, 5);
}

// "No effect" where EI's spread over the range is below no_effect_spread (1 %), else the better
// of the two fits when it reaches trend_r2, else none. Exact data, so every answer is known: a
// constant with a 0.9 % step has no effect even though a line fits it, 2 % is a trend.
TEST(Sweep, TrendIsNoEffectBelowTheSpreadThreshold) {
  const std::vector<double> x = {1, 2, 3, 4, 5};
  EXPECT_EQ(fit_trends(x, {10, 10, 10, 10, 10.09}).trend, Trend::no_effect);
  EXPECT_EQ(fit_trends(x, {10, 10.05, 10.1, 10.15, 10.2}).trend, Trend::linear);  // 2 %
  EXPECT_NEAR(fit_trends(x, {10, 10.05, 10.1, 10.15, 10.2}).spread, 0.02, 1e-12);
  EXPECT_EQ(fit_trends(x, {3, 5, 7, 9, 11}).trend, Trend::linear);    // 2 (x + 0.5)
  EXPECT_EQ(fit_trends(x, {3, 12, 27, 48, 75}).trend, Trend::power);  // 3 x^2
  EXPECT_EQ(fit_trends(x, {1, 3, 1, 3, 1}).trend, Trend::none);       // neither fits
  EXPECT_STREQ(to_string(Trend::no_effect), "no effect");
}

// The study claims no trend for k_pp, which changes EI by about 1e-7 relative
// (docs/validation.md), in any of its series; the parameters that matter keep theirs: k_aa linear,
// anchor distance and section length power laws, n_sections (saturating) and bridge (a peak)
// neither.
TEST(Sweep, KppHasNoEffectAndTheOthersKeepTheirTrends) {
  const std::vector<SweepSeries> all = run_sweep(default_sweep_plan());
  std::size_t kpp = 0;
  for (const SweepSeries& s : all)
    if (s.parameter == "k_pp") {
      ++kpp;
      EXPECT_EQ(s.fit.trend, Trend::no_effect) << s.modified;
      EXPECT_LT(s.fit.spread, no_effect_spread) << s.modified;
    } else if (s.modified.empty()) {
      EXPECT_GT(s.fit.spread, no_effect_spread) << s.parameter;
    }
  EXPECT_EQ(kpp, 7u);
  EXPECT_EQ(at_defaults(all, "k_aa").fit.trend, Trend::linear);
  EXPECT_EQ(at_defaults(all, "anchor_distance").fit.trend, Trend::power);
  EXPECT_EQ(at_defaults(all, "section_length").fit.trend, Trend::power);
  EXPECT_EQ(at_defaults(all, "n_sections").fit.trend, Trend::none);
  EXPECT_EQ(at_defaults(all, "bridge").fit.trend, Trend::none);
}

}  // namespace
}  // namespace tsg::test

namespace tsg::test {
namespace {

// Eq. 31's form fitted to the study: its exponents match the power trends, and it predicts the
// points left out within 10 % on average (measured 5.4 %; the form has no saturation in
// n_sections, which c3 stands in for by growing large).
TEST(Fit, Eq31FormPredictsPointsLeftOut) {
  const FitReport r = fit_ei_to_study(run_sweep(default_sweep_plan()));
  EXPECT_NEAR(r.f.c[2], 1.9, 0.15);    // anchor distance exponent
  EXPECT_NEAR(r.f.c[4], 2.15, 0.15);   // section length exponent
  EXPECT_NEAR(r.f.c[1], 0.055, 0.02);  // k_aa offset
  EXPECT_LT(r.held_out_mean_error, 0.1);
  EXPECT_GT(r.held_out, 20u);
}

// The demo's check: one backend twice agrees exactly; the float cpu backend stays near the
// double reference, but not on its bits.
TEST(Parity, BackendDivergence) {
  ChainSwarmParams chains;
  chains.chains = 4;
  chains.length = 8;
  chains.density = 0.3;
  const System system = build_chain_swarm(chains);
  Environment env;
  env.temperature = 1e-4;
  EXPECT_EQ(
      backend_divergence(system, env, 100, make_backend("cpu", {1}), make_backend("cpu", {2})), 0);
  const double apart = backend_divergence(system, env, 100, make_backend("cpu"),
                                          make_backend("reference"));
  EXPECT_GT(apart, 0);
  EXPECT_LT(apart, 1e-3);
}

}  // namespace
}  // namespace tsg::test
