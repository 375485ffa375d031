// The overdamped dynamics' checks at full size (lab_jobs.h: thermal_job), for `tsg thermal`
// and the validation report.
#include <string>

#include "lab/lab_jobs.h"
#include "measure/calibrate.h"
#include "measure/thermal.h"

namespace tsg {
namespace {

TensegrityParams filament(std::uint32_t sections, std::uint32_t section_length) {
  TensegrityParams p;
  p.n_sections = sections;
  p.section_length = section_length;
  return p;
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

}  // namespace

nlohmann::json thermal_job(const BackendFactory& backend, std::uint32_t scale,
                           const std::function<void(const nlohmann::json&)>& done) {
  nlohmann::json doc = {{"implicitness", 0.5}, {"checks", nlohmann::json::array()}};
  const auto line = [&](const char* check, double measured, double expected, const char* unit) {
    const nlohmann::json c = {{"check", check},
                              {"measured", measured},
                              {"expected", expected},
                              {"unit", unit},
                              {"ratio", measured / expected}};
    doc["checks"].push_back(c);
    if (done) done(c);
  };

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
  doc["real_microtubule"] = fluctuation_json(m);
  doc["real_microtubule"]["calibrated"] = {{"k_ap", c.params.k_ap},
                                           {"k_pa", c.params.k_pa},
                                           {"anchor_distance", c.params.anchor_distance},
                                           {"ei_n_m2", units.flexural_rigidity_si(c.ei_sim)}};
  FreeFilamentRun free;
  free.samples = 20000 / scale;
  const FreeFilamentShapes lp = free_filament_shapes(backend, c.params, liquid(1e-3, 300), free);
  line("free microtubule Lp (2.4 um)", lp.measured_lp_m, lp.expected_lp_m, "m");
  doc["free_filament_lp"] = shapes_json(lp, free);
  return doc;
}

}  // namespace tsg
