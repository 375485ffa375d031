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
#include "lab/lab_jobs.h"
#include "measure/calibrate.h"
#include "measure/thermal.h"

namespace tsg {
namespace {

struct Options {
  std::string backend = "cpu";
  std::string json, plot;
  bool quick = false;
};

// The clamped end's <y^2> against the step, for theta = 1/2 and 1 (3 x 5 particles, rms 0.5 %
// of L): the measurement behind the default dt and theta (docs/model.md).
nlohmann::json dt_study(const BackendFactory& backend, std::uint32_t steps) {
  nlohmann::json out = nlohmann::json::array();
  TensegrityParams filament;  // 3 x 5
  filament.n_sections = 3;
  filament.section_length = 5;
  for (double theta : {0.5, 1.0}) {
    for (double a : {0.1, 0.25, 0.5, 1.0, 2.0}) {
      const EndFluctuation f = end_fluctuation(backend, filament, liquid(1e-3, 0, theta), steps,
                                               1 / a, 0.005);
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
  std::printf("%-34s %12s %12s %-6s %8s\n", "check", "measured", "expected", "unit", "ratio");
  nlohmann::json doc = thermal_job(backend, scale, [](const nlohmann::json& c) {
    std::printf("%-34s %12.4g %12.4g %-6s %8.3f\n", c["check"].get<std::string>().c_str(),
                c["measured"].get<double>(), c["expected"].get<double>(),
                c["unit"].get<std::string>().c_str(), c["ratio"].get<double>());
  });
  doc["backend"] = o.backend;
  const nlohmann::json& m = doc["real_microtubule"];
  std::printf(
      "  real microtubule calibrated: k_ap %.4g, anchor distance %g diameters, EI %.3g N m^2; "
      "mean spring strain %.2g %%\n",
      m["calibrated"]["k_ap"].get<double>(), m["calibrated"]["anchor_distance"].get<double>(),
      m["calibrated"]["ei_n_m2"].get<double>(), 100 * m["mean_strain"].get<double>());
  const nlohmann::json& lp = doc["free_filament_lp"];
  std::printf(
      "  free Lp +- %.2g m (standard error), %llu shapes every %g tau_free = %.3g s, dt %.3g s\n",
      lp["lp_standard_error_m"].get<double>(),
      (unsigned long long)lp["samples"].get<std::uint64_t>(),
      lp["sample_every_tau_free"].get<double>(), lp["tau_free_s"].get<double>(),
      lp["time_step_s"].get<double>());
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
  cmd->add_option("--backend", opt->backend, "Backend (reference, cpu, lammps)")
      ->capture_default_str();
  cmd->add_flag("--quick", opt->quick, "A tenth of the samples (a few seconds)");
  add_plot_option(cmd, opt->plot,
                  "(measured too) the end fluctuation against dt for theta = 1/2 and 1");
  add_json_option(cmd, opt->json, "the measurements");
  cmd->callback([opt] { run(*opt); });
}

}  // namespace tsg
