// tsg run SCENE: a scene headless, with progress on a terminal, trajectory and observables
// written atomically, and a summary (or --json).
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "app/jobs.h"
#include "app/output.h"
#include "app/run_scene.h"
#include "backends/registry.h"
#include "io/atomic_file.h"
#include "io/xyz_trajectory.h"
#include "scene/scene_run.h"

namespace tsg {
namespace {

struct Observables {
  double kinetic_temperature = 0, max_speed = 0;
};

Observables observe(const NodeState& s, const System& system) {
  Observables o;
  std::size_t free_nodes = 0;
  for (std::size_t i = 0; i < s.velocity.size(); ++i) {
    if (system.nodes.fixed[i]) continue;
    const double v2 = dot(s.velocity[i], s.velocity[i]);
    o.kinetic_temperature += v2;
    o.max_speed = std::max(o.max_speed, std::sqrt(v2));
    ++free_nodes;
  }
  if (free_nodes) o.kinetic_temperature /= 3.0 * double(free_nodes);
  return o;
}

// Ctrl-C stops the run between chunks; the outputs' temporary files are then removed, so an
// interrupted run leaves nothing half-written.
volatile std::sig_atomic_t interrupted = 0;
void on_interrupt(int) { interrupted = 1; }

std::string resolve(const std::string& dir, const std::filesystem::path& p) {
  return (p.is_absolute() || dir.empty() ? p : std::filesystem::path(dir) / p).string();
}

}  // namespace

SceneResult run_scene(const Scene& scene, const RunSettings& settings) {
  const std::string backend = settings.backend.empty() ? scene.backend : settings.backend;
  const std::uint64_t cycles = settings.cycles.value_or(scene.cycles);
  if (!settings.out_dir.empty()) std::filesystem::create_directories(settings.out_dir);
  SceneRun run(scene, make_backend(backend, {scene.threads}));
  Simulation& sim = run.simulation();

  std::unique_ptr<XyzTrajectory> trajectory;
  std::unique_ptr<AtomicOutput> observables;
  const SceneOutput& out = scene.output;
  if (!out.trajectory.empty())
    trajectory = std::make_unique<XyzTrajectory>(resolve(settings.out_dir, out.trajectory),
                                                 scene.units.diameter_m);
  if (!out.observables.empty()) {
    observables = std::make_unique<AtomicOutput>(resolve(settings.out_dir, out.observables));
    observables->write("cycle,time_s,kinetic_temperature,max_speed,contacts,capped_contacts\n");
  }
  RunReport last{};
  auto record = [&] {
    const std::uint64_t c = sim.cycle();
    const bool frame = trajectory && (c % out.trajectory_every == 0 || c == cycles);
    const bool row = observables && (c % out.observables_every == 0 || c == cycles);
    if (!frame && !row) return;
    const NodeState state = sim.state();
    if (frame) trajectory->frame(scene.system, state, c, scene.units.time_s(double(c)));
    if (row) {
      const Observables o = observe(state, scene.system);
      char line[200];
      std::snprintf(line, sizeof line, "%llu,%.9g,%.9g,%.9g,%llu,%llu\n",
                    (unsigned long long)c, scene.units.time_s(double(c)),
                    o.kinetic_temperature, o.max_speed, (unsigned long long)last.contacts,
                    (unsigned long long)last.capped_contacts);
      observables->write(line);
    }
  };

  const bool progress = settings.progress && ::isatty(2);
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  RunReport total{};
  record();
  std::uint64_t chunk = 1;
  double shown = 0;
  interrupted = 0;
  auto* previous_int = std::signal(SIGINT, on_interrupt);
  auto* previous_term = std::signal(SIGTERM, on_interrupt);
  struct Restore {
    decltype(previous_int) i, t;
    ~Restore() {
      std::signal(SIGINT, i);
      std::signal(SIGTERM, t);
    }
  } restore{previous_int, previous_term};
  while (sim.cycle() < cycles) {
    if (interrupted)
      throw std::runtime_error("interrupted at cycle " + std::to_string(sim.cycle()) +
                               "; no output was written");
    // Stop at the next output cycle, in chunks of about a tenth of a second.
    std::uint64_t stop = std::min(cycles, sim.cycle() + chunk);
    for (std::uint64_t every : {out.trajectory_every, out.observables_every})
      stop = std::min(stop, (sim.cycle() / every + 1) * every);
    const double before = elapsed();
    const std::uint64_t before_cycle = sim.cycle();
    last = run.advance(stop - sim.cycle());
    total.cycles += last.cycles;
    total.contacts += last.contacts;
    total.capped_contacts += last.capped_contacts;
    record();
    const double took = elapsed() - before;
    if (took < 0.05 && stop - before_cycle == chunk) chunk = std::min<std::uint64_t>(chunk * 2, 1u << 20);
    if (took > 0.2 && chunk > 1) chunk /= 2;
    if (progress && elapsed() - shown > 0.25) {
      shown = elapsed();
      const double rate = double(sim.cycle()) / shown;
      std::fprintf(stderr, "\rcycle %llu / %llu  %.0f cycles/s  ETA %.1f s   ",
                   (unsigned long long)sim.cycle(), (unsigned long long)cycles, rate,
                   double(cycles - sim.cycle()) / rate);
    }
  }
  const double wall = elapsed();
  if (progress) std::fprintf(stderr, "\r%60s\r", "");
  if (trajectory) trajectory->commit();
  if (observables) observables->commit();

  const System& sys = scene.system;
  const std::size_t particles = sys.particle_count();
  nlohmann::json summary = {
      {"scene", scene.file.string()},
      {"backend", sim.backend().name()},
      {"nodes", sys.nodes.size()},
      {"particles", particles},
      {"anchors", sys.nodes.size() - particles},
      {"springs", sys.springs.size()},
      {"objects", scene.objects.size()},
      {"cycles", total.cycles},
      {"units", scene.units.name},
      {"wall_s", wall},
      {"cycles_per_s", double(total.cycles) / wall},
      {"contacts_per_cycle", total.cycles ? double(total.contacts) / double(total.cycles) : 0.0},
      {"capped_contacts", total.capped_contacts}};
  if (scene.units.real_time)
    summary["simulated_time_s"] = scene.units.time_s(double(total.cycles));
  if (trajectory)
    summary["trajectory"] = {{"file", trajectory->path()}, {"frames", trajectory->frames()},
                             {"format", "extended XYZ"}};
  if (observables) summary["observables"] = observables->path();
  return {summary, sim.state()};
}

void print_summary(const nlohmann::json& s) {
  std::printf("Ran %s: %zu objects, %zu particles, %zu anchors, %zu springs.\n",
              s["scene"].get<std::string>().c_str(), s["objects"].get<std::size_t>(),
              s["particles"].get<std::size_t>(), s["anchors"].get<std::size_t>(),
              s["springs"].get<std::size_t>());
  std::printf("%llu cycles on %s in %.2f s: %.0f cycles/s", s["cycles"].get<unsigned long long>(),
              s["backend"].get<std::string>().c_str(), s["wall_s"].get<double>(),
              s["cycles_per_s"].get<double>());
  if (s.contains("simulated_time_s"))
    std::printf(" (%.3g s of real time in %s units)", s["simulated_time_s"].get<double>(),
                s["units"].get<std::string>().c_str());
  std::printf(".\n");
  if (s.contains("trajectory"))
    std::printf("Trajectory: %s (%llu frames, extended XYZ: opens in VMD and OVITO)\n",
                s["trajectory"]["file"].get<std::string>().c_str(),
                s["trajectory"]["frames"].get<unsigned long long>());
  if (s.contains("observables"))
    std::printf("Observables: %s (CSV)\n", s["observables"].get<std::string>().c_str());
}

void add_run_command(CLI::App& app) {
  struct Options {
    std::string scene, json;
    RunSettings settings;
    bool quiet = false;
  };
  auto opt = std::make_shared<Options>();
  opt->settings.out_dir = "out/run";
  CLI::App* cmd = app.add_subcommand("run", "Run a scene file headless and write its outputs");
  cmd->add_option("scene", opt->scene, "Scene file (TOML, see docs/scenes.md)")->required();
  cmd->add_option("--cycles", opt->settings.cycles, "Run this many cycles instead of the scene's");
  cmd->add_option("--backend", opt->settings.backend, "Backend instead of the scene's");
  add_out_option(cmd, opt->settings.out_dir, "the scene's outputs");
  add_json_option(cmd, opt->json, "a summary");
  cmd->add_flag("--quiet", opt->quiet, "No progress line");
  cmd->callback([opt] {
    opt->settings.progress = !opt->quiet;
    const Scene scene = load_scene(opt->scene);
    const nlohmann::json summary = run_scene(scene, opt->settings).summary;
    print_summary(summary);
    write_json(opt->json, summary);
  });
}

}  // namespace tsg
