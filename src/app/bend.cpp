// tsg bend: the cantilever bend of a tensegrity filament (docs/mechanics.md): EI_sim (Eq. 25), EI
// in SI (Eq. 26), the profile against Eq. 28; dynamically (the thesis's protocol) or by one
// static solve.
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>

#include "app/jobs.h"
#include "app/object_options.h"
#include "app/output.h"
#include "backends/registry.h"
#include "core/error.h"
#include "io/atomic_file.h"
#include "io/parameter_json.h"
#include "io/svg_plot.h"
#include "measure/bend.h"
#include "measure/creep.h"
#include "scene/scene.h"

namespace tsg {
namespace {

nlohmann::json to_json(const BendResult& r, const Cantilever& c, const Units& u) {
  nlohmann::json j = {{"method", r.method},
                      {"ei_sim", r.ei_sim},
                      {"ei_si", u.flexural_rigidity_si(r.ei_sim)},
                      {"length", c.length},
                      {"length_m", u.length_m(c.length)},
                      {"deflection_end", r.deflection_end},
                      {"deflection_ratio", r.deflection_end / c.length},
                      {"profile_max_error", r.profile_max_error},
                      {"converged", r.converged}};
  if (r.method == "dynamic") {
    j["cycles"] = r.cycles;
    j["remaining_creep"] = r.remaining_creep;
  }
  return j;
}

}  // namespace

void add_bend_command(CLI::App& app) {
  struct Options {
    TensegrityParams p;
    std::string units = "microtubule", method = "dynamic", backend = "cpu", json, csv, plot;
    std::optional<double> push;
    std::uint32_t pushed = 0;
    std::string scene, object;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "bend", "Cantilever bend of a tensegrity filament: flexural rigidity and bending profile");
  add_object_options(cmd, opt->p);
  add_units_option(cmd, opt->units);
  cmd->add_option("--method", opt->method, "dynamic (the thesis's protocol), static, or both")
      ->check(CLI::IsMember({"dynamic", "static", "both"}))
      ->capture_default_str();
  cmd->add_option("--backend", opt->backend, "Backend for the dynamic bend")->capture_default_str();
  cmd->add_option("--push", opt->push,
                  "Force on each pushed particle (default: chosen so that y(L) = 1 % of L)");
  cmd->add_option("--pushed", opt->pushed, "End particles pushed (default: the last section)");
  cmd->add_option("--scene", opt->scene, "Take the filament from this scene file...");
  cmd->add_option("--object", opt->object, "...the tensegrity object of this name");
  add_json_option(cmd, opt->json, "the results");
  cmd->add_option("--csv", opt->csv, "Write the profile (x, y, Eq. 28) as CSV to this file");
  cmd->add_option("--plot", opt->plot, "Draw the profile against Eq. 28 into this SVG file");
  cmd->callback([opt] {
    Units units = units_named(opt->units);
    if (!opt->scene.empty()) {  // the object's parameters and the scene's units
      const Scene scene = load_scene(opt->scene, terminal_progress());
      const SceneObject* found = nullptr;
      for (const SceneObject& o : scene.objects)
        if (o.name == opt->object && o.type == "tensegrity") found = &o;
      if (!found)
        throw ParameterError(opt->scene + ": no tensegrity object named '" + opt->object +
                             "' (give --object NAME)");
      opt->p = found->params;
      units = scene.units;
    }
    // The push: given, or chosen so that y(L) = 1 % of L (small-deflection regime).
    const Cantilever c = opt->push ? make_cantilever(opt->p, opt->pushed, *opt->push)
                                   : make_small_deflection_cantilever(opt->p, opt->pushed);
    const double push = c.push;
    std::vector<BendResult> results;
    if (opt->method != "dynamic") results.push_back(bend_static(c));
    if (opt->method != "static") results.push_back(bend_dynamic(c, make_backend(opt->backend)));
    nlohmann::json doc = {{"params", parameters_json(opt->p)},
                          {"units", units.name},
                          {"pushed", c.pushed},
                          {"push", push}};
    for (const BendResult& r : results) doc[r.method] = to_json(r, c, units);
    if (opt->method != "static") {  // the viscoelastic times of the same load: load and release
      const CreepResult cr = creep(c, make_backend(opt->backend));
      doc["retardation_cycles"] = cr.retardation_cycles;
      doc["retardation_s"] = units.time_s(double(cr.retardation_cycles));
      doc["relaxation_cycles"] = cr.relaxation_cycles;
      doc["relaxation_s"] = units.time_s(double(cr.relaxation_cycles));
      std::printf(
          "retardation %llu cycles (%.3g s), relaxation after release %llu cycles (%.3g s)\n",
          (unsigned long long)cr.retardation_cycles, units.time_s(double(cr.retardation_cycles)),
          (unsigned long long)cr.relaxation_cycles, units.time_s(double(cr.relaxation_cycles)));
    }
    // The headline result: the dynamic one when measured (the ground truth), else the static.
    doc.update(to_json(results.back(), c, units));
    for (const BendResult& r : results) {
      std::printf(
          "%-8s EI_sim = %.6g  EI = %.4g N m^2  y(L) = %.4g (%.2f %% of L)  profile "
          "error %.2f %% of y(L)%s\n",
          r.method.c_str(), r.ei_sim, units.flexural_rigidity_si(r.ei_sim), r.deflection_end,
          100 * r.deflection_end / c.length, 100 * r.profile_max_error,
          r.method == "dynamic"
              ? (r.converged ? ("  converged after " + std::to_string(r.cycles) + " cycles").c_str()
                             : "  NOT converged")
              : "");
      if (r.deflection_end / c.length > 0.05)
        std::printf(
            "warning: y(L) is %.1f %% of L; Eq. 25 and 28 hold for small deflections "
            "(leave --push out to choose it automatically)\n",
            100 * r.deflection_end / c.length);
    }
    if (results.size() == 2)
      std::printf("static and dynamic EI differ by %.3f %%\n",
                  100 * (results[0].ei_sim / results[1].ei_sim - 1));
    const BendResult& r = results.back();
    const double L = c.length, F = double(c.pushed) * push;
    std::vector<double> beam;
    for (double x : r.x) beam.push_back(cantilever_deflection(F, L, r.ei_sim, x));
    if (!opt->csv.empty()) {
      std::string text = "x,y,y_eq28\n";
      for (std::size_t k = 0; k < r.x.size(); ++k) {
        char line[96];
        std::snprintf(line, sizeof line, "%.6g,%.9g,%.9g\n", r.x[k], r.y[k], beam[k]);
        text += line;
      }
      write_file_atomically(opt->csv, text);
    }
    if (!opt->plot.empty())
      write_svg(opt->plot,
                {"Cantilever profile (" + r.method + "), EI_sim " + std::to_string(r.ei_sim),
                 "x (diameters)",
                 "deflection y (diameters)",
                 false,
                 false,
                 {{"particles", r.x, r.y, true}, {"Eq. 28", r.x, beam, false}}});
    write_json(opt->json, doc);
  });
}

}  // namespace tsg
