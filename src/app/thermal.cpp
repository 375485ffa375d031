// tsg thermal: the overdamped dynamics checked against physics at full size (docs/validation.md):
// a free bead's diffusion, the end fluctuation of a clamped filament and of the real microtubule,
// a clamped filament's relaxation after release and the free real microtubule's persistence
// length. Measured beside expected, in SI.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "app/jobs.h"
#include "app/output.h"
#include "app/plot.h"
#include "backends/registry.h"
#include "core/cycle_constants.h"
#include "measure/calibrate.h"
#include "measure/thermal.h"

namespace tsg {
namespace {

struct Options {
  std::string backend = "cpu";
  std::string json, plot;
  bool quick = false;
};

TensegrityParams filament(std::uint32_t sections, std::uint32_t section_length) {
  TensegrityParams p;
  p.n_sections = sections;
  p.section_length = section_length;
  return p;
}

void line(const char* check, double measured, double expected, const char* unit) {
  std::printf("%-34s %12.4g %12.4g %-6s %8.3f\n", check, measured, expected, unit,
              measured / expected);
}

nlohmann::json filament_json(const ClampedFilament& f) {
  return {{"length_m", f.length_m},
          {"ei_n_m2", f.ei_n_m2},
          {"compliance_m_per_n", f.compliance},
          {"zeta_pa_s", f.zeta_pa_s},
          {"tau1_s", f.tau1_s}};
}

nlohmann::json fluctuation_json(const EndFluctuation& f) {
  return {{"filament", filament_json(f.filament)},
          {"time_step_s", f.time_step_s},
          {"kT_j", f.kT_j},
          {"steps", f.steps},
          {"measured_m2", f.measured_m2},
          {"expected_m2", f.expected_m2},
          {"ratio", f.measured_m2 / f.expected_m2},
          {"mean_strain", f.mean_strain}};
}

nlohmann::json shapes_json(const FreeFilamentShapes& s, const FreeFilamentRun& run) {
  std::vector<double> separation_m;
  std::vector<std::size_t> separation_sections;
  for (std::size_t k = 0; k < s.correlation.size(); ++k) {
    separation_sections.push_back(k);
    separation_m.push_back(double(k) * s.segment_m);
  }
  return {{"length_m", s.filament.length_m},
          {"ei_n_m2", s.filament.ei_n_m2},
          {"zeta_pa_s", s.filament.zeta_pa_s},
          {"tau_free_s", s.filament.tau_free_s},
          {"time_step_s", s.time_step_s},
          {"kT_j", s.kT_j},
          {"measured_lp_m", s.measured_lp_m},
          {"lp_standard_error_m", s.lp_error_m},
          {"expected_lp_m", s.expected_lp_m},
          {"ratio", s.measured_lp_m / s.expected_lp_m},
          {"fit_amplitude", s.amplitude},
          {"fitted_sections", {s.first_fitted, s.last_fitted}},
          {"separation_sections", separation_sections},
          {"separation_m", separation_m},
          {"correlation", s.correlation},
          {"samples", s.samples},
          {"sample_every_tau_free", run.sample_every_tau},
          {"equilibration_tau_free", run.equilibration_tau},
          {"steps_per_tau_free", run.steps_per_tau},
          {"equilibration_steps", s.equilibration_steps},
          {"steps", s.steps}};
}

// The clamped end's <y^2> against the step, for theta = 1/2 and 1 (3 x 5 particles, rms 0.5 %
// of L): the measurement behind the default dt and theta (docs/model.md).
nlohmann::json dt_study(const BackendFactory& backend, std::uint32_t steps) {
  nlohmann::json out = nlohmann::json::array();
  for (double theta : {0.5, 1.0}) {
    for (double a : {0.1, 0.25, 0.5, 1.0, 2.0}) {
      const EndFluctuation f = end_fluctuation(backend, filament(3, 5), liquid(1e-3, 0, theta),
                                               steps, 1 / a, 0.005);
      const double ratio = f.measured_m2 / f.expected_m2;
      std::printf("  theta %.1f, dt = %.2f tau_1: <y^2> ratio %.3f\n", theta, a, ratio);
      nlohmann::json entry = {{"implicitness", theta},
                              {"dt_over_tau1", a},
                              {"ratio", ratio},
                              {"steps", steps},
                              {"time_step_s", f.time_step_s},
                              {"tau1_s", f.filament.tau1_s}};
      out.push_back(entry);
    }
  }
  return out;
}

// What theta = 1 leaves of the first mode's variance, 1 / (1 + dt / (2 tau_1)), from dt = tau_1 /
// 10 to 2 tau_1 (the dt study's range), as a curve for its figure.
nlohmann::json first_mode_curve() {
  std::vector<double> a, ratio;
  for (int k = 0; k <= 40; ++k) {
    a.push_back(0.1 * std::pow(20.0, k / 40.0));
    ratio.push_back(1 / (1 + a.back() / 2));
  }
  return {{"dt_over_tau1", a}, {"ratio", ratio}};
}

void run(const Options& o) {
  const BackendFactory backend = [&] { return make_backend(o.backend); };
  const std::uint32_t scale = o.quick ? 10 : 1;
  nlohmann::json doc = {{"backend", o.backend}, {"implicitness", 0.5}};
  std::printf("%-34s %12s %12s %-6s %8s\n", "check", "measured", "expected", "unit", "ratio");

  const Diffusion d = bead_diffusion(backend, liquid(1e-3, 300), 1000, 500 / scale, 1e-6);
  line("bead diffusion D (water, 300 K)", d.measured_m2_per_s, d.expected_m2_per_s, "m^2/s");
  doc["bead_diffusion"] = {{"radius_m", 12e-9},
                           {"viscosity_pa_s", 1e-3},
                           {"temperature_k", 300},
                           {"samples", d.samples},
                           {"measured_m2_per_s", d.measured_m2_per_s},
                           {"expected_m2_per_s", d.expected_m2_per_s}};

  const EndFluctuation f = end_fluctuation(backend, filament(10, 10), liquid(1e-3, 0),
                                           200000 / scale, 10, 0.005);
  line("clamped end <y^2> (10 x 10)", f.measured_m2, f.expected_m2, "m^2");
  doc["end_fluctuation"] = fluctuation_json(f);

  const Relaxation r = released_cantilever(backend, filament(12, 10), liquid(1e-3, 0));
  line("release tau_1 (12 x 10)", r.measured_tau_s, r.filament.tau1_s, "s");
  doc["relaxation"] = {{"filament", filament_json(r.filament)},
                       {"measured_tau_s", r.measured_tau_s}};

  const Units units = microtubule_units();
  const CalibrateResult c = calibrate_overdamped(filament(10, 10),
                                                 2.2e-23 / units.flexural_rigidity_si(1));
  const EndFluctuation m = end_fluctuation(backend, c.params, liquid(1e-3, 300), 200000 / scale,
                                           10);
  line("real microtubule <y^2> (2.4 um)", m.measured_m2, m.expected_m2, "m^2");
  std::printf(
      "  calibrated: k_ap %.4g, anchor distance %g diameters, EI %.3g N m^2; mean "
      "spring strain %.2g %%\n",
      c.params.k_ap, c.params.anchor_distance, units.flexural_rigidity_si(c.ei_sim),
      100 * m.mean_strain);
  doc["real_microtubule"] = fluctuation_json(m);
  doc["real_microtubule"]["calibrated"] = {{"k_ap", c.params.k_ap},
                                           {"k_pa", c.params.k_pa},
                                           {"anchor_distance", c.params.anchor_distance},
                                           {"ei_n_m2", units.flexural_rigidity_si(c.ei_sim)}};
  FreeFilamentRun free;
  free.samples = 20000 / scale;
  const FreeFilamentShapes lp = free_filament_shapes(backend, c.params, liquid(1e-3, 300), free);
  line("free microtubule Lp (2.4 um)", lp.measured_lp_m, lp.expected_lp_m, "m");
  std::printf("  +- %.2g m (standard error), %llu shapes every %g tau_free = %.3g s, dt %.3g s\n",
              lp.lp_error_m, (unsigned long long)lp.samples, free.sample_every_tau,
              lp.filament.tau_free_s, lp.time_step_s);
  doc["free_filament_lp"] = shapes_json(lp, free);
  if (!o.plot.empty()) {
    doc["dt_study"] = dt_study(backend, 100000 / scale);
    doc["dt_first_mode"] = first_mode_curve();
  }
  write_json(o.json, doc);
  if (!o.plot.empty()) {
    draw_plot("thermal_dt", doc, o.plot, o.json);
    std::printf("wrote %s\n", o.plot.c_str());
  }
}

}  // namespace

void add_thermal_command(CLI::App& app) {
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "thermal",
      "Check the overdamped dynamics against physics: diffusion, equipartition, relaxation, the "
      "real microtubule clamped and free (docs/validation.md)");
  cmd->add_option("--backend", opt->backend, "reference or cpu")->capture_default_str();
  cmd->add_flag("--quick", opt->quick, "A tenth of the samples (a few seconds)");
  add_plot_option(cmd, opt->plot,
                  "(measured too) the end fluctuation against dt for theta = 1/2 and 1");
  add_json_option(cmd, opt->json, "the measurements");
  cmd->callback([opt] { run(*opt); });
}

}  // namespace tsg
