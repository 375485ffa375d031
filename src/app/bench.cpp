// tsg bench: engine throughput on chain swarms and the thesis's swarm scenes, as JSON.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "app/jobs.h"
#include "app/machine.h"
#include "app/output.h"
#include "backends/registry.h"
#include "core/cycle_constants.h"
#include "core/simulation.h"
#include "interact/haptic_device.h"
#include "interact/procedural_hand.h"
#include "io/atomic_file.h"
#include "measure/bend.h"
#include "measure/calibrate.h"
#include "measure/thermal.h"
#include "model/chain_swarm.h"
#include "molecule/molecule_model.h"
#include "scene/scene.h"
#include "session/hands_run.h"
#include "session/scene_backend.h"
#include "session/scene_run.h"
#include "view/render.h"
#if defined(TSG_HAVE_CUDA)
#include "backends/cuda.h"
#endif

namespace tsg {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct BenchCase {
  std::string name;
  System system;
  Environment env;
  nlohmann::json about;  // what the case is, for the JSON
  // Overdamped filaments: their tangent correlation is sampled during the timed run (the Lp
  // check at the case's dt); empty: none.
  std::vector<ObjectNodes> filaments = {};
  TensegrityParams filament_params = {};
};

// Chains of 100 particles: three densities at 10^5 nodes (the cost per cycle should not depend
// on how many contacts occur), and 10^4 ... 10^6 nodes at one density (how cost grows); then the
// thesis's swarm scenes (Table 13) from examples/; then generated swarms of the asked sizes
// (--swarm-nodes, the GPU's scale: none by default). Only the cases `wanted` names are built.
std::vector<BenchCase> bench_cases(bool quick, const std::vector<double>& swarm_nodes,
                                   const std::function<bool(const std::string&)>& wanted) {
  const std::uint32_t len = quick ? 10 : 100;
  const std::uint32_t base = quick ? 100 : 1000;
  std::vector<BenchCase> cases;
  auto chains = [&](const std::string& name, std::uint32_t n, double density) {
    if (!wanted(name)) return;
    ChainSwarmParams p;
    p.chains = n;
    p.length = len;
    p.density = density;
    Environment env;
    env.drag = 0.05;
    env.temperature = 1e-4;
    cases.push_back({name, build_chain_swarm(p), env, {{"density", density}}});
  };
  chains("chains_dilute", base, 0.01);
  chains("chains_medium", base, 0.1);
  chains("chains_dense", base, 0.5);
  chains("chains_1e4", base / 10, 0.1);
  chains("chains_1e6", base * 10, 0.1);
  // The thesis ran these at about 90 and 55 frames per second (one cycle per frame); the goal
  // here is twice what LAMMPS reaches on this machine for bead-spring filaments of this size.
  const struct {
    const char* name;
    double thesis_hz, goal;
  } swarms[] = {{"mt_swarm_128", 90, 2500}, {"mt_swarm_512", 55, 520}};
  for (const auto& sw : swarms) {
    if (!wanted(sw.name)) continue;
    const std::string file = std::string(TSG_EXAMPLES_DIR) + "/" + sw.name + ".toml";
    Scene scene = load_scene(file);
    cases.push_back({sw.name,
                     std::move(scene.system),
                     scene.environment,
                     {{"scene", file},
                      {"thesis_frame_rate_hz", sw.thesis_hz},
                      {"goal_cycles_per_s", sw.goal}}});
    if (quick) break;
  }
  // Real microtubules in physical time: the goal is twice what Cytosim reaches on this kind of
  // machine for the same scene (about 0.034 simulated s per wall s, one core, dt = 1 ms).
  if (!quick && wanted("overdamped_swarm")) {
    const std::string file = std::string(TSG_EXAMPLES_DIR) + "/overdamped_swarm.toml";
    Scene scene = load_scene(file);
    BenchCase c{"overdamped_swarm",
                std::move(scene.system),
                scene.environment,
                {{"scene", file},
                 {"time_step_s", scene.environment.time_step},
                 {"goal_simulated_s_per_wall_s", 0.07}}};
    for (const SceneObject& o : scene.objects) c.filaments.push_back(o.nodes);
    c.filament_params = scene.objects.front().params;
    cases.push_back(std::move(c));
  }
  // The tubulin dimer 1JFF (shipped with the examples) as an atomic model (6702 particles).
  const std::string pdb = std::string(TSG_EXAMPLES_DIR) + "/data/1jff.pdb.gz";
  if (!quick && wanted("molecule_1jff_atomic")) {
    const auto t0 = std::chrono::steady_clock::now();
    const Molecule m = read_molecule(pdb);
    const double load_s = seconds_since(t0);
    System system;
    add_atomic_model(system, m, {}, {}, 0);
    Environment env;
    cases.push_back({"molecule_1jff_atomic",
                     std::move(system),
                     env,
                     {{"file", pdb}, {"load_s", load_s}, {"goal_cycles_per_s", 900}}});
  }
  for (double n : swarm_nodes) {
    const std::uint32_t count = std::uint32_t(std::llround(n / len));
    chains("swarm_" + std::to_string(std::uint64_t(count) * len), count, 0.1);
  }
  return cases;
}

// The process's resident memory now (Linux: /proc/self/statm), in bytes; 0 where unknown.
double resident_bytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0;
  unsigned long size = 0, resident = 0;
  const int read = std::fscanf(f, "%lu %lu", &size, &resident);
  std::fclose(f);
  return read == 2 ? double(resident) * double(sysconf(_SC_PAGESIZE)) : 0;
}

// Per-step times of a backend that measures them (cuda with TSG_CUDA_PROFILE=1), with the
// achieved bandwidth of the modelled steps: compulsory bytes per launch / mean time per launch.
nlohmann::json step_times(const Backend& backend) {
  double peak = 0;
#if defined(TSG_HAVE_CUDA)
  if (backend.name() == "cuda") peak = cuda_peak_bandwidth();
#endif
  nlohmann::json steps = nlohmann::json::array();
  for (const StepTime& t : backend.step_times()) {
    const double mean = t.launches ? t.seconds / double(t.launches) : 0;
    nlohmann::json j = {{"step", t.step},
                        {"launches", t.launches},
                        {"seconds", t.seconds},
                        {"mean_us", 1e6 * mean}};
    if (t.bytes_per_launch > 0 && mean > 0) {
      j["bytes_per_launch"] = t.bytes_per_launch;
      j["gb_per_s"] = t.bytes_per_launch / mean / 1e9;
      if (peak > 0) j["fraction_of_peak_bandwidth"] = t.bytes_per_launch / mean / peak;
    }
    steps.push_back(std::move(j));
  }
  return steps;
}

// The free filaments' tangent correlation sampled every `every` cycles of a timed run, once
// `equilibration_tau` free first-mode times from the straight start have passed (as
// free_filament_shapes does), and its Lp against EI / kT.
struct LpSampler {
  static constexpr double equilibration_tau = 5;
  const BenchCase& c;
  FreeFilament filament;
  std::uint64_t every = 0, first_cycle = 0;
  TangentCorrelation correlation;
  double seconds = 0;  // spent sampling

  explicit LpSampler(const BenchCase& bench) : c(bench) {
    if (c.filaments.empty()) return;
    filament = free_filament(c.filament_params, c.env);
    const double cycles_per_tau = filament.tau_free_s / c.env.time_step;
    every = std::max<std::uint64_t>(1, std::uint64_t(cycles_per_tau / 4));
    first_cycle = std::uint64_t(std::ceil(equilibration_tau * cycles_per_tau));
  }
  void sample(const Simulation& sim) {
    if (every == 0 || sim.cycle() < first_cycle) return;
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<Vec3d> x = sim.state().position;
    for (const ObjectNodes& f : c.filaments) correlation.add(section_centroids(x, f));
    seconds += seconds_since(t0);
  }
  void report(nlohmann::json& r, std::uint64_t cycles, double wall) const {
    if (every == 0) return;
    const double kT = boltzmann_j_per_k * c.env.temperature_kelvin;
    const double segment_m = microtubule_units().length_m(c.filament_params.section_length);
    const double tau_covered = double(cycles) * c.env.time_step / filament.tau_free_s;
    r["lp_expected_m"] = filament.ei_n_m2 / kT;
    r["lp_ei_n_m2"] = filament.ei_n_m2;
    r["lp_tau_free_s"] = filament.tau_free_s;
    r["lp_first_mode_times_covered"] = tau_covered;
    r["lp_sample_every_cycles"] = every;
    r["lp_samples"] = correlation.axes();  // filament shapes: filaments x times
    r["lp_sampling_fraction_of_wall"] = seconds / wall;
    if (correlation.axes() == 0) {
      r["lp_note"] = "run shorter than " + std::to_string(int(equilibration_tau)) +
                     " first-mode times: the straight start is not forgotten, Lp not measured";
      return;
    }
    const std::vector<double> corr = correlation.mean();
    const double lp = fit_persistence_length(corr, segment_m).lp;
    r["lp_measured_m"] = lp;
    r["lp_ratio"] = lp / (filament.ei_n_m2 / kT);
    r["lp_correlation"] = corr;
    r["lp_segment_m"] = segment_m;
  }
};

nlohmann::json run_case(const BenchCase& c, const std::string& backend, int threads,
                        double min_seconds) {
  const std::size_t nodes = c.system.nodes.size(), springs = c.system.springs.size();
  const double rss_before = resident_bytes();
  Simulation sim(c.system, make_backend(backend, {threads}), c.env);
  sim.run(c.env.overdamped() ? 20 : 300);  // warm up: relax the overlaps of the random start,
                                           // first-touch memory (and the solver's patterns)
  const double memory_per_node = (resident_bytes() - rss_before) / double(nodes);
  std::uint64_t cycles = 0, contacts = 0, capped = 0, builds = 0, batch = 5;
  LpSampler lp(c);
  const auto t0 = std::chrono::steady_clock::now();
  double wall = 0;
  while (wall < min_seconds) {
    if (lp.every) batch = lp.every;  // the sampling interval, outside the engine's cycles
    const RunReport r = sim.run(batch);
    lp.sample(sim);
    cycles += r.cycles;
    contacts += r.contacts;
    capped += r.capped_contacts;
    builds += r.neighbour_list_builds;
    wall = seconds_since(t0);
    batch *= 2;
  }
  const double cps = double(cycles) / wall;
  nlohmann::json r = {{"name", c.name},
                      {"backend", backend},
                      {"threads", threads},
                      {"nodes", nodes},
                      {"particles", c.system.particle_count()},
                      {"springs", springs},
                      {"contacts_per_cycle", double(contacts) / double(cycles)},
                      {"capped_per_cycle", double(capped) / double(cycles)},
                      {"neighbour_list_builds_per_cycle", double(builds) / double(cycles)},
                      {"cycles", cycles},
                      {"wall_s", wall},
                      {"cycles_per_s", cps},
                      {"node_cycles_per_s", cps * double(nodes)},
                      {"device", sim.backend().device()}};
  if (const nlohmann::json steps = step_times(sim.backend()); !steps.empty()) {
    r["step_times"] = steps;  // measured without graphs: cycles_per_s is not the graph rate
    r["profiled"] = true;
  }
  if (c.env.overdamped()) r["simulated_seconds_per_wall_second"] = cps * c.env.time_step;
  lp.report(r, sim.cycle(), wall);
  r["resident_bytes_per_node"] = memory_per_node;  // the simulation's growth of the process
  r.update(c.about);
  return r;
}

// The mechanics lab's measurements on the default filament: one static solve, one dynamic
// bend to convergence and one calibration (to 1e-25 N m^2 in microtubule units), timed.
nlohmann::json bend_case(const std::string& backend) {
  const Cantilever c = make_cantilever(TensegrityParams{}, 0, 7.5e-6);  // y(L) about 1 % of L
  const auto t0 = std::chrono::steady_clock::now();
  const BendResult s = bend_static(c);
  const double static_s = seconds_since(t0);
  const auto t1 = std::chrono::steady_clock::now();
  const BendResult d = bend_dynamic(c, make_backend(backend));
  const double dynamic_s = seconds_since(t1);
  std::fprintf(stderr,
               "bend_default   static %.4f s (EI_sim %.5g), dynamic %.2f s (%llu cycles, "
               "EI_sim %.5g)\n",
               static_s, s.ei_sim, dynamic_s, (unsigned long long)d.cycles, d.ei_sim);
  const auto t2 = std::chrono::steady_clock::now();
  CalibrateRequest q;
  q.ei_sim = 1e-25 / microtubule_units().flexural_rigidity_si(1.0);
  const CalibrateResult cal = calibrate(q);
  const double calibrate_s = seconds_since(t2);
  std::fprintf(stderr, "calibrate      to 1e-25 N m^2 in %.3f s (static error %.1e)\n", calibrate_s,
               cal.relative_error);
  return {{"name", "bend_default"},
          {"calibrate_s", calibrate_s},
          {"calibrate_relative_error", cal.relative_error},
          {"backend", backend},
          {"nodes", c.system.nodes.size()},
          {"springs", c.system.springs.size()},
          {"cycles", d.cycles},
          {"cycles_per_s", double(d.cycles) / dynamic_s},
          {"node_cycles_per_s", double(d.cycles) * double(c.system.nodes.size()) / dynamic_s},
          {"static_solve_s", static_s},
          {"dynamic_bend_s", dynamic_s},
          {"ei_sim_static", s.ei_sim},
          {"ei_sim_dynamic", d.ei_sim}};
}

// The viewer's renderer on the swarm scenes, headless at 1280x720 (Mesa's llvmpipe without a
// GPU): frames per second with one cycle per frame (the thesis's setting; drawing and
// simulating overlap), and what each costs alone: frames with the simulation paused, and cycles
// without drawing.
nlohmann::json view_case(const std::string& scene_name, const std::string& backend, bool quick) {
  const Scene scene = load_scene(std::string(TSG_EXAMPLES_DIR) + "/" + scene_name + ".toml");
  const auto dir = std::filesystem::temp_directory_path() /
                   ("tsg_bench_view_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  RenderOptions o;
  o.settings.backend = backend;
  o.frames = quick ? 2 : 40;
  o.width = quick ? 64 : 1280;
  o.height = quick ? 36 : 720;
  o.out = (dir / "frame.png").string();
  o.video = false;
  o.settings.cycles_per_frame = 1;
  const RenderResult live = render_scene(scene, o);
  o.settings.cycles_per_frame = 0;  // paused: drawing alone
  const RenderResult drawing = render_scene(scene, o);
  std::filesystem::remove_all(dir);

  SceneRun run(scene, scene_backend(scene, backend)());
  run.advance(1);  // the first neighbour list
  const auto t0 = std::chrono::steady_clock::now();
  for (std::uint64_t f = 0; f < o.frames; ++f) {
    run.advance(1);
    [[maybe_unused]] const NodeState snapshot = run.simulation().state();  // as the viewer does
  }
  const double simulating = seconds_since(t0);

  const double frames = double(o.frames);
  return {{"name", "view_" + scene_name},
          {"nodes", scene.system.nodes.size()},
          {"particles", scene.system.particle_count()},
          {"width", o.width},
          {"height", o.height},
          {"frames", o.frames},
          {"cycles_per_frame", 1},
          {"frames_per_s", frames / live.wall_s},
          {"draw_ms_per_frame", 1e3 * live.draw_s / frames},
          {"simulate_ms_per_frame", 1e3 * live.simulate_s / frames},
          {"paused_frames_per_s", frames / drawing.wall_s},
          {"draw_alone_ms_per_frame", 1e3 * drawing.draw_s / frames},
          {"simulate_alone_ms_per_cycle", 1e3 * simulating / frames},
          {"gl", live.gl}};
}

// What two particle hands and their twelve haptic sites add: a scene replayed with both hands
// pushing (procedural, haptic commands to a simulated stick) against the same scene and cycles
// without hands; and the latency from each tracking sample to the frame's last haptic command.
nlohmann::json hands_case(const std::string& name, Scene scene, std::uint64_t cycles_per_frame,
                          const std::string& backend, int threads, std::uint64_t frames) {
  scene.hands.cycles_per_frame = cycles_per_frame;
  ProceduralSource source(gesture_script("push"), Hand::right, true);
  const std::unique_ptr<HapticDevice> stick = open_simulated_device();
  FrameClock clock(scene.hands.frame_rate_hz);
  HandsRun with(scene, source, make_backend(backend, {threads}), stick.get(), clock);
  SceneRun without(scene, make_backend(backend, {threads}));
  // Frames with and without hands alternate, so that a change in the machine's load while
  // the case runs falls on both alike.
  double latency_sum = 0, latency_max = 0, with_s = 0, without_s = 0, engine_s = 0;
  std::size_t touching = 0;
  for (std::uint64_t f = 0; f < frames; ++f) {
    const auto t0 = std::chrono::steady_clock::now();
    clock.next();
    const HandsFrame r = with.frame();
    with_s += seconds_since(t0);
    engine_s += r.simulate_s;
    latency_sum += r.latency_s;
    latency_max = std::max(latency_max, r.latency_s);
    for (const auto& h : r.hands)
      for (const HapticSiteFrame& site : h->sites) touching += site.contact.touching;
    const auto t1 = std::chrono::steady_clock::now();
    without.advance(cycles_per_frame);
    without_s += seconds_since(t1);
  }
  const double cycles = double(frames * cycles_per_frame);
  const double frame_s = 1.0 / scene.hands.frame_rate_hz;
  std::fprintf(stderr,
               "%-14s hands add %.2f us per cycle (%+.0f %%; %.3f ms per frame outside "
               "the engine); latency mean %.2f ms, max %.2f ms (frame %.2f ms)\n",
               name.c_str(), (with_s - without_s) / cycles * 1e6, 100 * (with_s / without_s - 1),
               (with_s - engine_s) / double(frames) * 1e3, latency_sum / double(frames) * 1e3,
               latency_max * 1e3, frame_s * 1e3);
  return {{"name", name},
          {"backend", backend},
          {"hands", 2},
          {"haptic_sites", 12},
          {"hand_particles",
           with.hand(Hand::left)->nodes.size() + with.hand(Hand::right)->nodes.size()},
          {"nodes_without_hands", scene.system.nodes.size()},
          {"frames", frames},
          {"cycles_per_frame", cycles_per_frame},
          {"touching_site_frames", touching},
          {"wall_with_hands_s", with_s},
          {"wall_without_hands_s", without_s},
          {"added_per_cycle_s", (with_s - without_s) / cycles},
          {"added_fraction", with_s / without_s - 1},
          {"outside_engine_per_frame_s", (with_s - engine_s) / double(frames)},
          {"latency_mean_s", latency_sum / double(frames)},
          {"latency_max_s", latency_max},
          {"frame_budget_s", frame_s},
          {"stick", stick->summary()}};
}

}  // namespace

void add_bench_command(CLI::App& app) {
  struct Options {
    std::string json, backend = "cpu";
    int threads = 0;
    bool quick = false, view = false;
    double min_seconds = 1.0, time_step = 0;
    std::vector<double> swarm_nodes;
    std::string only;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "bench", "Measure engine throughput on chain swarms and the swarm scenes");
  add_json_option(cmd, opt->json, "the results");
  cmd->add_option("--backend", opt->backend, "Backend to measure")->capture_default_str();
  cmd->add_option("--threads", opt->threads, "OpenMP threads (0: all cores)")
      ->capture_default_str();
  cmd->add_flag("--quick", opt->quick, "Tiny sizes and short runs (for tests)");
  cmd->add_option("--case", opt->only, "Only the cases whose name starts with this (e.g. hands)");
  cmd->add_option("--min-time", opt->min_seconds, "Seconds to time each case")
      ->capture_default_str();
  cmd->add_option("--time-step", opt->time_step,
                  "The overdamped cases' time step (s) instead of their scene's (speed and the Lp "
                  "check at another dt)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--swarm-nodes", opt->swarm_nodes,
                  "Also generated chain swarms of about these many nodes (e.g. 1e6,1e7)")
      ->delimiter(',')
      ->check(CLI::Range(100.0, 4.0e9));
  cmd->add_flag("--view", opt->view,
                "Measure the viewer's renderer (headless, 1280x720) on the swarm scenes instead");
  cmd->callback([opt] {
    const double min_seconds = opt->quick ? 0.01 : opt->min_seconds;
    nlohmann::json results = nlohmann::json::array();
    if (opt->view) {
      std::fprintf(stderr, "%-18s %8s %9s %8s %8s | %9s %8s | %8s\n", "case", "nodes", "frames/s",
                   "draw ms", "sim ms", "paused/s", "draw ms", "sim ms");
      for (const char* name : {"mt_swarm_128", "mt_swarm_512"}) {
        nlohmann::json r = view_case(name, opt->backend, opt->quick);
        std::fprintf(stderr, "%-18s %8zu %9.1f %8.1f %8.1f | %9.1f %8.1f | %8.1f\n",
                     r["name"].get<std::string>().c_str(), r["nodes"].get<std::size_t>(),
                     r["frames_per_s"].get<double>(), r["draw_ms_per_frame"].get<double>(),
                     r["simulate_ms_per_frame"].get<double>(),
                     r["paused_frames_per_s"].get<double>(),
                     r["draw_alone_ms_per_frame"].get<double>(),
                     r["simulate_alone_ms_per_cycle"].get<double>());
        results.push_back(std::move(r));
      }
    } else {
      const auto wanted = [&](const std::string& name) { return name.rfind(opt->only, 0) == 0; };
      std::fprintf(stderr, "%-14s %9s %14s %18s %12s\n", "case", "nodes", "cycles/s",
                   "node-cycles/s", "contacts");
      for (BenchCase& c : bench_cases(opt->quick, opt->swarm_nodes, wanted)) {
        if (opt->time_step > 0 && c.env.overdamped()) {
          c.env.time_step = opt->time_step;
          c.about["time_step_s"] = opt->time_step;
        }
        nlohmann::json r = run_case(c, opt->backend, opt->threads, min_seconds);
        std::fprintf(stderr, "%-14s %9zu %14.1f %18.3e %12.0f\n", c.name.c_str(),
                     r["nodes"].get<std::size_t>(), r["cycles_per_s"].get<double>(),
                     r["node_cycles_per_s"].get<double>(), r["contacts_per_cycle"].get<double>());
        if (r.contains("lp_expected_m")) {
          if (r.contains("lp_measured_m"))
            std::fprintf(stderr, "  Lp %.4g m against EI/kT %.4g m (ratio %.3f), %llu shapes",
                         r["lp_measured_m"].get<double>(), r["lp_expected_m"].get<double>(),
                         r["lp_ratio"].get<double>(),
                         (unsigned long long)r["lp_samples"].get<std::uint64_t>());
          else
            std::fprintf(stderr, "  Lp not measured: %s", r["lp_note"].get<std::string>().c_str());
          std::fprintf(stderr, "; %.1f first-mode times run, sampling %.2f %% of the wall time\n",
                       r["lp_first_mode_times_covered"].get<double>(),
                       100 * r["lp_sampling_fraction_of_wall"].get<double>());
        }
        results.push_back(std::move(r));
      }
      if (!opt->quick && wanted("bend_default")) results.push_back(bend_case(opt->backend));
      const std::string examples = TSG_EXAMPLES_DIR;
      const std::uint64_t hand_frames = opt->quick ? 5 : 360;
      if (wanted("hands_push"))
        results.push_back(hands_case("hands_push", load_scene(examples + "/hands_push.toml"), 100,
                                     opt->backend, opt->threads == 0 ? 1 : opt->threads,
                                     hand_frames));
      if (!opt->quick && wanted("hands_mt_swarm_128")) {
        // The 128-filament swarm with two hands in its middle, at the cycles per frame a 90 Hz
        // frame leaves on this machine's cpu backend.
        Scene swarm = load_scene(examples + "/mt_swarm_128.toml");
        swarm.hands.hand.origin = {75, 75, 75};
        results.push_back(hands_case("hands_mt_swarm_128", std::move(swarm), 10, opt->backend,
                                     opt->threads, 180));
      }
    }
    nlohmann::json machine = machine_description();
    machine["device"] = make_backend(opt->backend, {opt->threads})->device();
    const nlohmann::json doc = {{"machine", machine}, {"results", results}};
    write_json(opt->json, doc);
    if (!opt->json.empty() && opt->json != "-")
      std::fprintf(stderr, "wrote %s\n", opt->json.c_str());
  });
}

}  // namespace tsg
