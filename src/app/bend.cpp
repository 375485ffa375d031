// tsg bend: the cantilever bend of a tensegrity filament (docs/mechanics.md): EI_sim (Eq. 25), EI
// in SI (Eq. 26), the profile against Eq. 28; dynamically (the thesis's protocol) or by one
// static solve.
#include <cstdio>
#include <nlohmann/json.hpp>

#include "app/jobs.h"
#include "app/object_options.h"
#include "app/output.h"
#include "app/plot.h"
#include "backends/registry.h"
#include "core/error.h"
#include "io/atomic_file.h"
#include "lab/lab_jobs.h"
#include "scene/scene.h"

namespace tsg {

void add_bend_command(CLI::App& app) {
  struct Options {
    BendJob job;
    std::string units = "microtubule", backend = "cpu", json, csv, plot;
    std::string scene, object;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "bend", "Cantilever bend of a tensegrity filament: flexural rigidity and bending profile");
  add_object_options(cmd, opt->job.params);
  add_units_option(cmd, opt->units);
  cmd->add_option("--method", opt->job.method, "dynamic (the thesis's protocol), static, or both")
      ->check(CLI::IsMember({"dynamic", "static", "both"}))
      ->capture_default_str();
  cmd->add_option("--backend", opt->backend, "Backend for the dynamic bend")->capture_default_str();
  cmd->add_option("--push", opt->job.push,
                  "Force on each pushed particle (default: chosen so that y(L) = 1 % of L)");
  cmd->add_option("--pushed", opt->job.pushed, "End particles pushed (default: the last section)");
  cmd->add_option("--scene", opt->scene, "Take the filament from this scene file...");
  cmd->add_option("--object", opt->object, "...the tensegrity object of this name");
  add_json_option(cmd, opt->json, "the results");
  cmd->add_option("--csv", opt->csv, "Write the profile (x, y, Eq. 28) as CSV to this file");
  add_plot_option(cmd, opt->plot, "the profile against Eq. 28");
  cmd->callback([opt] {
    BendJob& job = opt->job;
    job.units = units_named(opt->units);
    if (!opt->scene.empty()) {  // the object's parameters and the scene's units
      const Scene scene = load_scene(opt->scene, terminal_progress());
      const SceneObject* found = nullptr;
      std::string names;
      for (const SceneObject& o : scene.objects) {
        if (o.name == opt->object && o.type == "tensegrity") found = &o;
        if (o.type == "tensegrity" && names.find("'" + o.name + "'") == std::string::npos)
          names += (names.empty() ? "'" : ", '") + o.name + "'";
      }
      if (!found)
        throw ParameterError(opt->scene + ": no tensegrity object named '" + opt->object +
                             "' (give --object NAME; " +
                             (names.empty() ? "the scene has none" : "it has " + names) + ")");
      job.params = found->params;
      job.units = scene.units;
    }
    const std::string backend = opt->backend;
    const nlohmann::json doc = bend_job(job, [backend] { return make_backend(backend); });
    if (doc.contains("retardation_cycles"))
      std::printf(
          "retardation %llu cycles (%.3g s), relaxation after release %llu cycles (%.3g s)\n",
          doc["retardation_cycles"].get<unsigned long long>(), doc["retardation_s"].get<double>(),
          doc["relaxation_cycles"].get<unsigned long long>(), doc["relaxation_s"].get<double>());
    const double length = doc["length"];
    for (const char* method : {"static", "dynamic"}) {
      if (!doc.contains(method)) continue;
      const nlohmann::json& r = doc[method];
      const double y = r["deflection_end"];
      std::string converged;
      if (r.contains("cycles"))
        converged = r["converged"] ? "  converged after " + r["cycles"].dump() + " cycles"
                                   : "  NOT converged";
      std::printf(
          "%-8s EI_sim = %.6g  EI = %.4g N m^2  y(L) = %.4g (%.2f %% of L)  profile "
          "error %.2f %% of y(L)%s\n",
          method, r["ei_sim"].get<double>(), r["ei_si"].get<double>(), y, 100 * y / length,
          100 * r["profile_max_error"].get<double>(), converged.c_str());
      if (y / length > 0.05)
        std::printf(
            "warning: y(L) is %.1f %% of L; Eq. 25 and 28 hold for small deflections "
            "(leave --push out to choose it automatically)\n",
            100 * y / length);
    }
    if (doc.contains("static") && doc.contains("dynamic"))
      std::printf(
          "static and dynamic EI differ by %.3f %%\n",
          100 *
              (doc["static"]["ei_sim"].get<double>() / doc["dynamic"]["ei_sim"].get<double>() - 1));
    const std::vector<double> x = doc["x"], y = doc["y"], beam = doc["y_eq28"];
    if (!opt->csv.empty()) {
      std::string text = "x,y,y_eq28\n";
      for (std::size_t k = 0; k < x.size(); ++k) {
        char line[96];
        std::snprintf(line, sizeof line, "%.6g,%.9g,%.9g\n", x[k], y[k], beam[k]);
        text += line;
      }
      write_file_atomically(opt->csv, text);
    }
    write_json(opt->json, doc);
    if (!opt->plot.empty()) draw_plot("bend", doc, opt->plot, opt->json);
  });
}

}  // namespace tsg
