#include "lab/lab_jobs.h"

#include "core/error.h"
#include "io/parameter_json.h"
#include "measure/bend.h"
#include "measure/creep.h"
#include "measure/fit.h"
#include "measure/linear.h"
#include "measure/stability.h"

namespace tsg {
namespace {

// The scales of the job's units, so that a reader (the plotting script) can give SI beside the
// simulation units: lengths when a diameter is a physical length (real_length), times when a
// cycle is a physical time (real_time), forces and rigidities when both are.
nlohmann::json unit_scales(const Units& u) {
  nlohmann::json j = parameters_json(u);
  j["real_length"] = u.real_length;
  j["real_time"] = u.real_time;
  return j;
}

nlohmann::json bend_json(const BendResult& r, const Cantilever& c, const Units& u) {
  std::vector<double> beam;
  for (double x : r.x)
    beam.push_back(cantilever_deflection(double(c.pushed) * c.push, c.length, r.ei_sim, x));
  nlohmann::json j = {{"method", r.method},
                      {"ei_sim", r.ei_sim},
                      {"ei_si", u.flexural_rigidity_si(r.ei_sim)},
                      {"length", c.length},
                      {"length_m", u.length_m(c.length)},
                      {"deflection_end", r.deflection_end},
                      {"deflection_ratio", r.deflection_end / c.length},
                      {"profile_max_error", r.profile_max_error},
                      {"converged", r.converged},
                      {"x", r.x},
                      {"y", r.y},
                      {"y_eq28", beam}};
  if (r.method == "dynamic") {
    j["cycles"] = r.cycles;
    j["remaining_creep"] = r.remaining_creep;
  }
  return j;
}

}  // namespace

nlohmann::json bend_job(const BendJob& job, const BackendFactory& backend) {
  if (job.method != "dynamic" && job.method != "static" && job.method != "both")
    throw ParameterError("method must be \"dynamic\", \"static\" or \"both\", got \"" + job.method +
                         "\"");
  const Cantilever c = job.push ? make_cantilever(job.params, job.pushed, *job.push)
                                : make_small_deflection_cantilever(job.params, job.pushed);
  const Units& u = job.units;
  nlohmann::json doc = {{"params", parameters_json(job.params)},
                        {"units", u.name},
                        {"unit_scales", unit_scales(u)},
                        {"pushed", c.pushed},
                        {"push", c.push},
                        {"push_n", u.force_n(c.push)}};
  nlohmann::json headline;
  if (job.method != "dynamic") headline = doc["static"] = bend_json(bend_static(c), c, u);
  if (job.method != "static") {
    headline = doc["dynamic"] = bend_json(bend_dynamic(c, backend()), c, u);
    // The viscoelastic times of the same load: load and release.
    const CreepResult cr = creep(c, backend());
    doc["retardation_cycles"] = cr.retardation_cycles;
    doc["retardation_s"] = u.time_s(double(cr.retardation_cycles));
    doc["relaxation_cycles"] = cr.relaxation_cycles;
    doc["relaxation_s"] = u.time_s(double(cr.relaxation_cycles));
  }
  doc.update(headline);
  return doc;
}

nlohmann::json creep_job(const TensegrityParams& params, const Units& u,
                         const BackendFactory& backend) {
  const Cantilever c = make_small_deflection_cantilever(params);
  const CreepResult r = creep(c, backend());
  std::vector<double> time_s;
  for (double cycle : r.cycle) time_s.push_back(u.time_s(cycle));
  return {{"params", parameters_json(params)},
          {"units", u.name},
          {"unit_scales", unit_scales(u)},
          {"push", c.push},
          {"push_n", u.force_n(c.push)},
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
          {"converged", r.converged},
          {"cycle", r.cycle},
          {"time_s", time_s},
          {"deflection", r.deflection},
          {"fit", fitted_deflection(r)}};
}

nlohmann::json calibrate_job(const CalibrateJob& job, const BackendFactory& backend) {
  const Units& u = job.units;
  require_positive("ei (the target flexural rigidity)", job.ei);  // as given, before units
  CalibrateRequest q = job.request;
  q.ei_sim = job.ei / u.flexural_rigidity_si(1.0);
  if (job.overdamped && job.verify)
    throw ParameterError(
        "verify: the dynamic bend is the thesis's update, which these parameters are not stable "
        "in; the overdamped calibration takes the static solve's EI, as the overdamped dynamics "
        "settles to it");
  const CalibrateResult r = job.overdamped ? calibrate_overdamped(q.start, q.ei_sim, q.tolerance)
                                           : calibrate(q);
  nlohmann::json doc = {{"params", parameters_json(r.params)},
                        {"units", u.name},
                        {"unit_scales", unit_scales(u)},
                        {"ei_target", job.ei},
                        {"ei_target_sim", q.ei_sim},
                        {"ei_measured", u.flexural_rigidity_si(r.ei_sim)},
                        {"ei_measured_sim", r.ei_sim},
                        {"relative_error", r.relative_error},
                        {"method", "static"},
                        {"stiffest_mode", r.stiffest_mode},
                        {"dynamics", job.overdamped ? "overdamped" : "thesis"},
                        {"scene_snippet", toml_snippet(r.params)}};
  if (!job.overdamped) {
    doc["stability_limit"] = r.limit;
    doc["reachable_ei"] = {u.flexural_rigidity_si(r.ei_min), u.flexural_rigidity_si(r.ei_max)};
  }
  if (job.verify) {
    const BendResult d = bend_dynamic(make_small_deflection_cantilever(r.params), backend());
    doc["ei_measured"] = u.flexural_rigidity_si(d.ei_sim);
    doc["ei_measured_sim"] = d.ei_sim;
    doc["relative_error"] = d.ei_sim / q.ei_sim - 1;
    doc["method"] = "dynamic";
    doc["ei_static_sim"] = r.ei_sim;
    doc["cycles"] = d.cycles;
  }
  return doc;
}

nlohmann::json stability_job(const TensegrityParams& params, const std::vector<double>& k_aa,
                             const std::vector<double>& k_ap, const Units& u,
                             const BackendFactory& backend) {
  const std::uint64_t cycles = stability_cycles;  // pushed for as long, then released
  const StabilityMap map = stability_map(params, k_aa, k_ap, backend, cycles);
  nlohmann::json cells = nlohmann::json::array();
  for (const StabilityCell& c : map.cells)
    cells.push_back({{"k_aa", c.k_aa},
                     {"k_ap", c.k_ap},
                     {"observed", to_string(c.observed)},
                     {"stiffest_mode", c.stiffest_mode},
                     {"limit", c.limit},
                     {"predicted", c.predicted_stable() ? "stable" : "break"},
                     {"disagrees", c.disagrees()},
                     {"energy_ratio", c.energy_ratio}});
  return {{"params", parameters_json(params)},
          {"units", u.name},
          {"unit_scales", unit_scales(u)},
          {"drag", Environment{}.drag},
          {"cycles", cycles},
          {"cycles_s", u.time_s(double(cycles))},
          {"k_aa", map.k_aa},
          {"k_ap", map.k_ap},
          {"cells", cells},
          {"disagreements", map.disagreements}};
}

nlohmann::json sweep_job(const SweepPlan& plan, const Units& u) {
  const std::vector<SweepSeries> series = run_sweep(plan);
  nlohmann::json list = nlohmann::json::array();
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
           {"r2", s.fit.power_r2}}},
         {"spread", s.fit.spread},
         {"trend", to_string(s.fit.trend)}});
  }
  return {{"params", parameters_json(plan.defaults)},
          {"units", u.name},
          {"unit_scales", unit_scales(u)},
          {"no_effect_spread", no_effect_spread},
          {"trend_r2", trend_r2},
          {"series", list},
          {"findings", assess_findings(series)}};
}

nlohmann::json fit_job() {
  const FitReport r = fit_ei_to_study(run_sweep(default_sweep_plan()));
  nlohmann::json points = nlohmann::json::array();
  for (const FitReport::Point& p : r.points)
    points.push_back(
        {{"ei_sim", p.measured}, {"predicted", p.predicted}, {"held_out", p.held_out}});
  return {{"form",
           "EI_sim = c0 (k_aa + c1) k_ap anchor_distance^c2 (n_sections + c3) "
           "section_length^c4 (bridge + c5)"},
          {"c", r.f.c},
          {"fitted_points", r.fitted},
          {"held_out_points", r.held_out},
          {"rms_log_error", r.rms_log_error},
          {"held_out_mean_error", r.held_out_mean_error},
          {"held_out_max_error", r.held_out_max_error},
          {"data", "tsg sweep (static solve), bridge <= 3"},
          {"points", points}};
}

}  // namespace tsg
