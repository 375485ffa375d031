// tsg creep, calibrate, stability, sweep, fit: the mechanics laboratory's other jobs
// (docs/mechanics.md). Each prints what it found and writes --json.
#include <cstdio>
#include <nlohmann/json.hpp>

#include "app/jobs.h"
#include "app/object_options.h"
#include "app/output.h"
#include <cmath>
#include <filesystem>

#include "backends/registry.h"
#include "io/atomic_file.h"
#include "io/parameter_json.h"
#include "io/svg_plot.h"
#include "measure/calibrate.h"
#include "measure/creep.h"
#include "measure/fit.h"
#include "measure/linear.h"
#include "measure/stability.h"
#include "measure/sweep.h"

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
  cmd->add_option("--plot", opt->plot, "Draw the deflection and both fits into this SVG file");
  cmd->callback([opt] {
    const Units u = units_named(opt->units);
    const Cantilever c = make_small_deflection_cantilever(opt->p);
    const double push = c.push;
    const CreepResult r = creep(c, make_backend(opt->backend));
    std::printf("load:     tau = %.0f cycles (%.3g s), R^2 = %.4f, retardation %llu cycles\n",
                r.load.tau, u.time_s(r.load.tau), r.load.r2,
                (unsigned long long)r.retardation_cycles);
    std::printf("recovery: tau = %.0f cycles (%.3g s), R^2 = %.4f, relaxation %llu cycles\n",
                r.recovery.tau, u.time_s(r.recovery.tau), r.recovery.r2,
                (unsigned long long)r.relaxation_cycles);
    std::printf("permanent deformation: %.3g %% of the deflection at release%s\n",
                100 * r.permanent_deformation, r.converged ? "" : " (NOT settled)");
    write_json(opt->json, {{"params", parameters_json(opt->p)},
                           {"units", u.name},
                           {"push", push},
                           {"tau_load", r.load.tau},
                           {"tau_load_s", u.time_s(r.load.tau)},
                           {"y_inf", r.load.amplitude},
                           {"r2_load", r.load.r2},
                           {"tau_recovery", r.recovery.tau},
                           {"tau_recovery_s", u.time_s(r.recovery.tau)},
                           {"r2_recovery", r.recovery.r2},
                           {"release_cycle", r.release_cycle},
                           {"retardation_cycles", r.retardation_cycles},
                           {"relaxation_cycles", r.relaxation_cycles},
                           {"permanent_deformation", r.permanent_deformation},
                           {"converged", r.converged}});
    if (!opt->csv.empty()) {
      std::string text = "cycle,time_s,deflection\n";
      for (std::size_t k = 0; k < r.cycle.size(); ++k) {
        char line[96];
        std::snprintf(line, sizeof line, "%.0f,%.9g,%.9g\n", r.cycle[k], u.time_s(r.cycle[k]),
                      r.deflection[k]);
        text += line;
      }
      write_file_atomically(opt->csv, text);
    }
    if (!opt->plot.empty()) {
      const std::vector<double> fit = fitted_deflection(r);
      write_svg(opt->plot, {"Creep and recovery of the end deflection",
                            "cycle",
                            "deflection y(L) (diameters)",
                            false,
                            false,
                            {{"simulation", r.cycle, r.deflection, false},
                             {"Kelvin-Voigt fits", r.cycle, fit, false}}});
    }
  });
}

void add_calibrate(CLI::App& app) {
  struct Options {
    CalibrateRequest q;
    double ei = 3.7e-24;
    std::string units = "microtubule", json, backend = "cpu";
    bool verify = false, overdamped = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("calibrate",
                                     "Find filament parameters for a flexural rigidity EI (N m^2)");
  cmd->add_option("--ei", opt->ei, "Target EI in N m^2 (simulation units with --units simulation)")
      ->capture_default_str();
  add_object_options(cmd, opt->q.start);
  add_units_option(cmd, opt->units);
  cmd->add_flag("--fix-anchor-distance", opt->q.fix_anchor_distance,
                "Keep --anchor-distance; adjust k_ap only");
  cmd->add_flag("--fix-length", opt->q.fix_length,
                "Keep --sections x --section-length; otherwise longer sections are taken when "
                "the target is above what this length reaches");
  cmd->add_flag("--overdamped", opt->overdamped,
                "For the overdamped dynamics: no stability limit (k_ap alone sets EI at the "
                "given formation and anchor distance) and one k_pa for every set unless "
                "--k-pa is given (docs/model.md)");
  cmd->add_flag("--verify", opt->verify, "Also measure the result with a dynamic bend");
  cmd->add_option("--backend", opt->backend, "Backend for --verify")->capture_default_str();
  add_json_option(cmd, opt->json, "the results");
  cmd->callback([opt] {
    const Units u = units_named(opt->units);
    opt->q.ei_sim = opt->ei / u.flexural_rigidity_si(1.0);
    if (opt->overdamped) {
      if (opt->verify)
        throw CLI::ValidationError("--verify",
                                   "the dynamic bend is the thesis's update, which these "
                                   "parameters are not stable in; --overdamped takes the "
                                   "static solve's EI, as the overdamped dynamics settles to it");
    }
    const CalibrateResult r = opt->overdamped ? calibrate_overdamped(opt->q.start, opt->q.ei_sim,
                                                                     opt->q.tolerance)
                                              : calibrate(opt->q);
    std::printf("EI target %.4g N m^2 = EI_sim %.6g; static EI_sim %.6g (%+.2e); ", opt->ei,
                opt->q.ei_sim, r.ei_sim, r.relative_error);
    if (opt->overdamped)
      std::printf("stiffest mode %.4g (no stability limit: overdamped)\n", r.stiffest_mode);
    else
      std::printf("stiffest mode %.3f of limit %.3f\n", r.stiffest_mode, r.limit);
    nlohmann::json doc = {{"params", parameters_json(r.params)},
                          {"ei_target", opt->ei},
                          {"ei_target_sim", opt->q.ei_sim},
                          {"ei_measured", u.flexural_rigidity_si(r.ei_sim)},
                          {"ei_measured_sim", r.ei_sim},
                          {"relative_error", r.relative_error},
                          {"method", "static"},
                          {"stiffest_mode", r.stiffest_mode},
                          {"dynamics", opt->overdamped ? "overdamped" : "thesis"}};
    if (!opt->overdamped) {
      doc["stability_limit"] = r.limit;
      doc["reachable_ei"] = {u.flexural_rigidity_si(r.ei_min), u.flexural_rigidity_si(r.ei_max)};
    }
    if (opt->verify) {
      const BendResult d = bend_dynamic(make_small_deflection_cantilever(r.params),
                                        make_backend(opt->backend));
      const double err = d.ei_sim / opt->q.ei_sim - 1;
      std::printf("dynamic bend: EI_sim %.6g (%+.3f %%) after %llu cycles\n", d.ei_sim, 100 * err,
                  (unsigned long long)d.cycles);
      doc["ei_measured"] = u.flexural_rigidity_si(d.ei_sim);
      doc["ei_measured_sim"] = d.ei_sim;
      doc["relative_error"] = err;
      doc["method"] = "dynamic";
      doc["ei_static_sim"] = r.ei_sim;
    }
    std::printf("\nScene snippet%s:\n%s",
                opt->overdamped ? " (with [environment] dynamics = \"overdamped\")" : "",
                toml_snippet(r.params).c_str());
    write_json(opt->json, doc);
  });
}

void add_stability(CLI::App& app) {
  struct Options {
    TensegrityParams p;
    std::vector<double> k_aa = {0.05, 0.1, 0.2, 0.3, 0.5, 0.8, 1.0, 1.5};
    std::vector<double> k_ap = {0.05, 0.1, 0.2, 0.3, 0.5, 0.6, 1.0, 1.5};
    std::string units = "microtubule", backend = "cpu", json;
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
  cmd->callback([opt] {
    const Units u = units_named(opt->units);
    const std::uint64_t cycles = stability_cycles;  // pushed for as long, then released
    std::printf("each cell: pushed for %llu cycles (%.3g s), then released for as long\n",
                (unsigned long long)cycles, u.time_s(double(cycles)));
    const StabilityMap map = stability_map(
        opt->p, opt->k_aa, opt->k_ap, [&] { return make_backend(opt->backend); }, cycles);
    nlohmann::json cells = nlohmann::json::array();
    std::printf("k_ap \\ k_aa");
    for (double a : opt->k_aa) std::printf(" %10g", a);
    std::printf("\n");
    for (std::size_t row = 0; row < map.k_ap.size(); ++row) {
      std::printf("%10g ", map.k_ap[row]);
      for (std::size_t column = 0; column < map.k_aa.size(); ++column) {
        const StabilityCell& c = map.cells[row * map.k_aa.size() + column];
        std::printf(" %10s", to_string(c.observed));
        cells.push_back({{"k_aa", c.k_aa},
                         {"k_ap", c.k_ap},
                         {"observed", to_string(c.observed)},
                         {"stiffest_mode", c.stiffest_mode},
                         {"limit", c.limit},
                         {"predicted", c.predicted_stable() ? "stable" : "break"},
                         {"energy_ratio", c.energy_ratio}});
      }
      std::printf("\n");
    }
    std::printf("prediction (stiffest mode < %.3f) disagrees with the run in %d of %zu cells\n",
                stability_limit(Environment{}.drag), map.disagreements, cells.size());
    write_json(opt->json, {{"params", parameters_json(opt->p)},
                           {"units", u.name},
                           {"drag", Environment{}.drag},
                           {"cycles", cycles},
                           {"cycles_s", u.time_s(double(cycles))},
                           {"cells", cells},
                           {"disagreements", map.disagreements}});
  });
}

void add_sweep(CLI::App& app) {
  struct Options {
    SweepPlan plan = default_sweep_plan();
    std::string units = "microtubule", json, csv, out;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "sweep", "The thesis's parameter study (Fig. 24): EI against each parameter, with trends");
  add_object_options(cmd, opt->plan.defaults);
  add_units_option(cmd, opt->units);
  add_json_option(cmd, opt->json, "every series and fit");
  cmd->add_option("--csv", opt->csv, "Write parameter, modified, value, ei_sim as CSV");
  add_out_option(cmd, opt->out, "one SVG per parameter (none when not given)");
  cmd->callback([opt] {
    const Units u = units_named(opt->units);
    const std::vector<SweepSeries> series = run_sweep(opt->plan);
    nlohmann::json list = nlohmann::json::array();
    std::string csv = "parameter,modified,value,ei_sim\n";
    for (const SweepSeries& s : series) {
      std::vector<double> ei_si;
      for (double ei : s.ei_sim) ei_si.push_back(u.flexural_rigidity_si(ei));
      list.push_back(
          {{"parameter", s.parameter},
           {"modified", s.modified},
           {"x", s.x},
           {"ei_sim", s.ei_sim},
           {"ei_si", ei_si},
           {"linear", {{"slope", s.fit.slope}, {"offset", s.fit.offset}, {"r2", s.fit.r2}}},
           {"power",
            {{"coefficient", s.fit.coefficient},
             {"exponent", s.fit.exponent},
             {"r2", s.fit.power_r2}}}});
      for (std::size_t k = 0; k < s.x.size(); ++k) {
        char line[160];
        std::snprintf(line, sizeof line, "%s,%s,%.9g,%.9g\n", s.parameter.c_str(),
                      s.modified.c_str(), s.x[k], s.ei_sim[k]);
        csv += line;
      }
      if (s.modified.empty())
        std::printf("%-16s linear R^2 %.4f (EI ~ x + %.3g), power exponent %.3f (R^2 %.4f)\n",
                    s.parameter.c_str(), s.fit.r2, s.fit.offset, s.fit.exponent, s.fit.power_r2);
    }
    const std::vector<std::string> findings = assess_findings(series);
    std::printf("\nThe thesis's findings on these objects:\n");
    for (const std::string& f : findings) std::printf("- %s\n", f.c_str());
    if (!opt->csv.empty()) write_file_atomically(opt->csv, csv);
    if (!opt->out.empty()) {
      for (const std::string& name : object_parameters()) {
        Plot plot{"EI_sim against " + name + " (static solve)", name, "EI_sim", false, false, {}};
        for (const SweepSeries& s : series)
          if (s.parameter == name)
            plot.series.push_back(
                {s.modified.empty() ? "defaults" : s.modified, s.x, s.ei_sim, false});
        write_svg(output_file(opt->out, "sweep_" + name + ".svg").string(), plot);
      }
    }
    write_json(opt->json, {{"params", parameters_json(opt->plan.defaults)},
                           {"units", u.name},
                           {"series", list},
                           {"findings", findings}});
  });
}

void add_fit(CLI::App& app) {
  auto out = std::make_shared<std::string>("out/fit");
  CLI::App* cmd = app.add_subcommand(
      "fit", "Fit the thesis's Eq. 31 form to the parameter study; write the coefficients");
  add_out_option(cmd, *out, "ei_fit.json, the coefficients (the shipped one is in data)");
  cmd->callback([out] {
    const std::string file = output_file(*out, "ei_fit.json").string();
    const FitReport r = fit_ei_to_study(run_sweep(default_sweep_plan()));
    const auto& c = r.f.c;
    std::printf(
        "EI_sim = %.4g (k_aa + %.4g) k_ap a^%.3f (n_sections + %.4g) section_length^%.3f "
        "(bridge + %.4g)\n",
        c[0], c[1], c[2], c[3], c[4], c[5]);
    std::printf(
        "fitted on %zu points (rms error of log EI %.3f); on %zu points left out: mean "
        "error %.1f %%, largest %.1f %%\n",
        r.fitted, r.rms_log_error, r.held_out, 100 * r.held_out_mean_error,
        100 * r.held_out_max_error);
    write_json(file, {{"form",
                       "EI_sim = c0 (k_aa + c1) k_ap anchor_distance^c2 (n_sections + c3) "
                       "section_length^c4 (bridge + c5)"},
                      {"c", c},
                      {"fitted_points", r.fitted},
                      {"held_out_points", r.held_out},
                      {"rms_log_error", r.rms_log_error},
                      {"held_out_mean_error", r.held_out_mean_error},
                      {"held_out_max_error", r.held_out_max_error},
                      {"data", "tsg sweep (static solve), bridge <= 3"}});
    std::printf("wrote %s\n", file.c_str());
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
