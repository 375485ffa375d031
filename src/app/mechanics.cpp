// tsg creep, calibrate, stability, sweep, fit: the mechanics laboratory's other jobs
// (docs/mechanics.md). Each prints what it found and writes --json.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "app/jobs.h"
#include "app/object_options.h"
#include "app/output.h"
#include "app/plot.h"
#include "backends/registry.h"
#include "io/atomic_file.h"
#include "lab/lab_jobs.h"
#include "measure/linear.h"
#include "measure/stability.h"

namespace tsg {
namespace {

void add_creep(CLI::App& app) {
  struct Options {
    TensegrityParams p;
    std::string units = "microtubule", backend = "cpu", json, csv, plot;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("creep",
                                     "Load, hold and release a cantilever: Kelvin-Voigt fits");
  add_object_options(cmd, opt->p);
  add_units_option(cmd, opt->units);
  cmd->add_option("--backend", opt->backend)->capture_default_str();
  add_json_option(cmd, opt->json, "the results");
  cmd->add_option("--csv", opt->csv, "Write cycle, time_s, deflection as CSV to this file");
  add_plot_option(cmd, opt->plot, "the deflection over both fits");
  cmd->callback([opt] {
    const std::string backend = opt->backend;
    const nlohmann::json r = creep_job(opt->p, units_named(opt->units),
                                       [backend] { return make_backend(backend); });
    std::printf("load:     tau = %.0f cycles (%.3g s), R^2 = %.4f, retardation %llu cycles\n",
                r["tau_load"].get<double>(), r["tau_load_s"].get<double>(),
                r["r2_load"].get<double>(), r["retardation_cycles"].get<unsigned long long>());
    std::printf("recovery: tau = %.0f cycles (%.3g s), R^2 = %.4f, relaxation %llu cycles\n",
                r["tau_recovery"].get<double>(), r["tau_recovery_s"].get<double>(),
                r["r2_recovery"].get<double>(), r["relaxation_cycles"].get<unsigned long long>());
    std::printf("permanent deformation: %.3g %% of the deflection at release%s\n",
                100 * r["permanent_deformation"].get<double>(),
                r["converged"] ? "" : " (NOT settled)");
    const std::vector<double> cycle = r["cycle"], time_s = r["time_s"],
                              deflection = r["deflection"], fit = r["fit"];
    if (!opt->csv.empty()) {
      std::string text = "cycle,time_s,deflection\n";
      for (std::size_t k = 0; k < cycle.size(); ++k) {
        char line[96];
        std::snprintf(line, sizeof line, "%.0f,%.9g,%.9g\n", cycle[k], time_s[k], deflection[k]);
        text += line;
      }
      write_file_atomically(opt->csv, text);
    }
    write_json(opt->json, r);
    if (!opt->plot.empty()) draw_plot("creep", r, opt->plot, opt->json);
  });
}

void add_calibrate(CLI::App& app) {
  struct Options {
    CalibrateJob job;
    std::string units = "microtubule", json, backend = "cpu";
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("calibrate",
                                     "Find filament parameters for a flexural rigidity EI (N m^2)");
  cmd->add_option("--ei", opt->job.ei,
                  "Target EI in N m^2 (simulation units with --units simulation)")
      ->capture_default_str();
  add_object_options(cmd, opt->job.request.start);
  add_units_option(cmd, opt->units);
  cmd->add_flag("--fix-anchor-distance", opt->job.request.fix_anchor_distance,
                "Keep --anchor-distance; adjust k_ap only");
  cmd->add_flag("--fix-length", opt->job.request.fix_length,
                "Keep --sections x --section-length; otherwise longer sections are taken when "
                "the target is above what this length reaches");
  cmd->add_flag("--overdamped", opt->job.overdamped,
                "For the overdamped dynamics: no stability limit (k_ap alone sets EI at the "
                "given formation and anchor distance) and one k_pa for every set unless "
                "--k-pa is given (docs/model.md)");
  cmd->add_flag("--verify", opt->job.verify, "Also measure the result with a dynamic bend");
  cmd->add_option("--backend", opt->backend, "Backend for --verify")->capture_default_str();
  add_json_option(cmd, opt->json, "the results");
  cmd->callback([opt] {
    CalibrateJob& job = opt->job;
    job.units = units_named(opt->units);
    if (job.overdamped && job.verify)
      throw CLI::ValidationError("--verify",
                                 "the dynamic bend is the thesis's update, which these "
                                 "parameters are not stable in; --overdamped takes the "
                                 "static solve's EI, as the overdamped dynamics settles to it");
    const std::string backend = opt->backend;
    const nlohmann::json r = calibrate_job(job, [backend] { return make_backend(backend); });
    const double target_sim = r["ei_target_sim"];
    const double static_sim = r.value("ei_static_sim", r["ei_measured_sim"].get<double>());
    std::printf("EI target %.4g N m^2 = EI_sim %.6g; static EI_sim %.6g (%+.2e); ", job.ei,
                target_sim, static_sim, static_sim / target_sim - 1);
    if (job.overdamped)
      std::printf("stiffest mode %.4g (no stability limit: overdamped)\n",
                  r["stiffest_mode"].get<double>());
    else
      std::printf("stiffest mode %.3f of limit %.3f\n", r["stiffest_mode"].get<double>(),
                  r["stability_limit"].get<double>());
    if (job.verify)
      std::printf("dynamic bend: EI_sim %.6g (%+.3f %%) after %llu cycles\n",
                  r["ei_measured_sim"].get<double>(), 100 * r["relative_error"].get<double>(),
                  r["cycles"].get<unsigned long long>());
    std::printf("\nScene snippet%s:\n%s",
                job.overdamped ? " (with [environment] dynamics = \"overdamped\")" : "",
                r["scene_snippet"].get<std::string>().c_str());
    write_json(opt->json, r);
  });
}

void add_stability(CLI::App& app) {
  struct Options {
    TensegrityParams p;
    std::vector<double> k_aa = {0.05, 0.1, 0.2, 0.3, 0.5, 0.8, 1.0, 1.5};
    std::vector<double> k_ap = {0.05, 0.1, 0.2, 0.3, 0.5, 0.6, 1.0, 1.5};
    std::string units = "microtubule", backend = "cpu", json, plot;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "stability", "Map stable / vibrating / break over k_aa x k_ap (the thesis's Table 12)");
  add_object_options(cmd, opt->p);
  add_units_option(cmd, opt->units);
  cmd->add_option("--kaa-values", opt->k_aa, "k_aa across")->delimiter(',');
  cmd->add_option("--kap-values", opt->k_ap, "k_ap down")->delimiter(',');
  cmd->add_option("--backend", opt->backend)->capture_default_str();
  add_json_option(cmd, opt->json, "the map");
  add_plot_option(cmd, opt->plot, "the map with the predicted limit");
  cmd->callback([opt] {
    const Units u = units_named(opt->units);
    std::printf("each cell: pushed for %llu cycles (%.3g s), then released for as long\n",
                (unsigned long long)stability_cycles, u.time_s(double(stability_cycles)));
    const std::string backend = opt->backend;
    const nlohmann::json map = stability_job(opt->p, opt->k_aa, opt->k_ap, u,
                                             [backend] { return make_backend(backend); });
    const nlohmann::json& cells = map["cells"];
    std::printf("k_ap \\ k_aa");
    for (double a : opt->k_aa) std::printf(" %10g", a);
    std::printf("\n");
    for (std::size_t row = 0; row < opt->k_ap.size(); ++row) {
      std::printf("%10g ", opt->k_ap[row]);
      for (std::size_t column = 0; column < opt->k_aa.size(); ++column)
        std::printf(" %10s",
                    cells[row * opt->k_aa.size() + column]["observed"].get<std::string>().c_str());
      std::printf("\n");
    }
    std::printf("prediction (stiffest mode < %.3f) disagrees with the run in %d of %zu cells\n",
                stability_limit(Environment{}.drag), map["disagreements"].get<int>(), cells.size());
    write_json(opt->json, map);
    if (!opt->plot.empty()) draw_plot("stability", map, opt->plot, opt->json);
  });
}

// One line per parameter at the defaults: the trend claimed, or "no effect" when EI's spread over
// the range is below the threshold (measure/sweep.h).
void print_trend(const nlohmann::json& s, double no_effect_spread) {
  const std::string parameter = s["parameter"], trend = s["trend"];
  const double spread = s["spread"];
  if (trend == "no effect")
    std::printf("%-16s no effect: EI spread %.2g %% over the range (below %.0f %%)\n",
                parameter.c_str(), 100 * spread, 100 * no_effect_spread);
  else if (trend == "linear")
    std::printf("%-16s linear: EI ~ x %c %.3g (R^2 %.4f)\n", parameter.c_str(),
                s["linear"]["offset"].get<double>() < 0 ? '-' : '+',
                std::abs(s["linear"]["offset"].get<double>()), s["linear"]["r2"].get<double>());
  else if (trend == "power")
    std::printf("%-16s power law: EI ~ x^%.3f (R^2 in log-log %.4f)\n", parameter.c_str(),
                s["power"]["exponent"].get<double>(), s["power"]["r2"].get<double>());
  else
    std::printf(
        "%-16s no linear or power trend (R^2 %.4f linear, %.4f in log-log; EI spread "
        "%.2g %%)\n",
        parameter.c_str(), s["linear"]["r2"].get<double>(), s["power"]["r2"].get<double>(),
        100 * spread);
}

void add_sweep(CLI::App& app) {
  struct Options {
    SweepPlan plan = default_sweep_plan();
    std::string units = "microtubule", json, csv, plot;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "sweep", "The thesis's parameter study (Fig. 24): EI against each parameter, with trends");
  add_object_options(cmd, opt->plan.defaults);
  add_units_option(cmd, opt->units);
  add_json_option(cmd, opt->json, "every series and fit");
  cmd->add_option("--csv", opt->csv, "Write parameter, modified, value, ei_sim as CSV");
  add_plot_option(cmd, opt->plot, "EI against every parameter (a panel each)");
  cmd->callback([opt] {
    const nlohmann::json doc = sweep_job(opt->plan, units_named(opt->units));
    std::string csv = "parameter,modified,value,ei_sim\n";
    for (const nlohmann::json& s : doc["series"]) {
      const std::string parameter = s["parameter"], modified = s["modified"];
      const std::vector<double> x = s["x"], ei_sim = s["ei_sim"];
      for (std::size_t k = 0; k < x.size(); ++k) {
        char line[160];
        std::snprintf(line, sizeof line, "%s,%s,%.9g,%.9g\n", parameter.c_str(), modified.c_str(),
                      x[k], ei_sim[k]);
        csv += line;
      }
      if (modified.empty()) print_trend(s, doc["no_effect_spread"]);
    }
    std::printf("\nThe thesis's findings on these objects:\n");
    for (const nlohmann::json& f : doc["findings"])
      std::printf("- %s\n", f.get<std::string>().c_str());
    if (!opt->csv.empty()) write_file_atomically(opt->csv, csv);
    write_json(opt->json, doc);
    if (!opt->plot.empty()) draw_plot("sweep", doc, opt->plot, opt->json);
  });
}

void add_fit(CLI::App& app) {
  auto out = std::make_shared<std::string>("out/fit");
  CLI::App* cmd = app.add_subcommand(
      "fit", "Fit the thesis's Eq. 31 form to the parameter study; write the coefficients");
  add_out_option(cmd, *out, "ei_fit.json, the coefficients (the shipped one is in data)");
  auto plot = std::make_shared<std::string>();
  add_plot_option(cmd, *plot, "the fitted form against the measured EI");
  cmd->callback([out, plot] {
    const std::string file = output_file(*out, "ei_fit.json").string();
    const nlohmann::json r = fit_job();
    const std::vector<double> c = r["c"];
    std::printf(
        "EI_sim = %.4g (k_aa + %.4g) k_ap a^%.3f (n_sections + %.4g) section_length^%.3f "
        "(bridge + %.4g)\n",
        c[0], c[1], c[2], c[3], c[4], c[5]);
    std::printf(
        "fitted on %llu points (rms error of log EI %.3f); on %llu points left out: mean "
        "error %.1f %%, largest %.1f %%\n",
        r["fitted_points"].get<unsigned long long>(), r["rms_log_error"].get<double>(),
        r["held_out_points"].get<unsigned long long>(),
        100 * r["held_out_mean_error"].get<double>(), 100 * r["held_out_max_error"].get<double>());
    write_json(file, r);
    std::printf("wrote %s\n", file.c_str());
    if (!plot->empty()) draw_plot("fit", r, *plot, file);
  });
}

}  // namespace

void add_mechanics_commands(CLI::App& app) {
  add_fit(app);
  add_creep(app);
  add_calibrate(app);
  add_stability(app);
  add_sweep(app);
}

}  // namespace tsg
