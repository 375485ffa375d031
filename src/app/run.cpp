// tsg run SCENE: a scene headless, with progress on a terminal, trajectory and observables
// written atomically, and a summary (or --json).
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "app/jobs.h"
#include "app/output.h"
#include "app/run_scene.h"
#include "io/checkpoint.h"
#include "io/trajectory.h"
#include "scene/step_advice.h"
#include "session/run_to_end.h"
#include "session/scene_backend.h"

namespace tsg {
namespace {

// Ctrl-C, SIGTERM (timeout, a batch system) and SIGHUP (a closed terminal) stop the run between
// chunks, keeping what it wrote.
volatile std::sig_atomic_t interrupted = 0;
void on_interrupt(int signal) { interrupted = signal; }

}  // namespace

SceneResult run_scene(const Scene& scene, const RunSettings& settings) {
  const std::uint64_t cycles = settings.cycles.value_or(scene.cycles);
  const bool progress = settings.progress && ::isatty(2);
  double shown = 0;
  interrupted = 0;
  auto* previous_int = std::signal(SIGINT, on_interrupt);
  auto* previous_term = std::signal(SIGTERM, on_interrupt);
  auto* previous_hup = std::signal(SIGHUP, on_interrupt);
  struct Restore {
    decltype(previous_int) i, t, h;
    ~Restore() {
      std::signal(SIGINT, i);
      std::signal(SIGTERM, t);
      std::signal(SIGHUP, h);
    }
  } restore{previous_int, previous_term, previous_hup};
  if (!scene.environment.overdamped() && scene.environment.drag == 0)
    std::fprintf(stderr,
                 "warning: drag = 0: nothing takes energy out of the motion, so loads and kicks "
                 "accelerate the objects without bound (give drag > 0 for a viscous medium)\n");
  if (const std::string advice = time_step_advice(scene); !advice.empty())
    std::fprintf(stderr, "warning: %s\n", advice.c_str());
  std::optional<Checkpoint> resume;
  if (!settings.resume.empty()) resume = read_checkpoint(settings.resume);
  const SteadyClock clock;
  const EndResult r = run_to_end(
      scene, scene_backend(scene, settings.backend)(), cycles, settings.out_dir, clock,
      [&](const RunProgress& p) {
        if (progress && p.elapsed_s - shown > 0.25) {
          shown = p.elapsed_s;
          const double rate = double(p.cycle) / shown;
          std::fprintf(stderr, "\rcycle %llu / %llu  %.0f cycles/s  ETA %.1f s   ",
                       (unsigned long long)p.cycle, (unsigned long long)p.cycles, rate,
                       double(p.cycles - p.cycle) / rate);
        }
        return !interrupted;
      },
      {settings.checkpoint, settings.checkpoint_every, resume ? &*resume : nullptr});
  if (progress) std::fprintf(stderr, "\r%60s\r", "");

  const System& sys = scene.system;
  const std::size_t particles = sys.particle_count();
  const RunReport& total = r.total;
  nlohmann::json summary = {
      {"scene", scene.file.string()},
      {"backend", r.backend},
      {"nodes", sys.nodes.size()},
      {"particles", particles},
      {"anchors", sys.nodes.size() - particles},
      {"springs", sys.springs.size()},
      {"objects", scene.objects.size()},
      {"cycles", total.cycles},
      {"cycle", resume ? resume->cycle + total.cycles : total.cycles},
      {"units", scene.units.name},
      {"wall_s", r.wall_s},
      {"cycles_per_s", double(total.cycles) / r.wall_s},
      {"contacts_per_cycle", total.cycles ? double(total.contacts) / double(total.cycles) : 0.0},
      {"capped_contacts", total.capped_contacts}};
  if (scene.physical_time()) summary["simulated_time_s"] = scene.time_s(total.cycles);
  if (!r.trajectory.empty())
    summary["trajectory"] = {{"file", r.trajectory},
                             {"frames", r.trajectory_frames},
                             {"format", trajectory_format(r.trajectory)},
                             {"topology", r.topology}};
  if (!r.observables.empty()) summary["observables"] = r.observables;
  if (!r.checkpoint.empty()) summary["restart_file"] = r.checkpoint;
  if (resume) summary["resumed_from"] = {{"file", settings.resume}, {"cycle", resume->cycle}};
  if (r.stopped)
    summary["stopped_by"] = interrupted == SIGINT    ? "SIGINT"
                            : interrupted == SIGTERM ? "SIGTERM"
                                                     : "SIGHUP";
  return {summary, r.final_state, r.stopped ? int(interrupted) : 0};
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
    std::printf(" (%.3g s of physical time)", s["simulated_time_s"].get<double>());
  std::printf(".\n");
  if (s.contains("trajectory")) {
    const nlohmann::json& t = s["trajectory"];
    const auto frames = t["frames"].get<unsigned long long>();
    const std::string format = t["format"].get<std::string>();
    std::printf("Trajectory: %s (%llu frame%s, %s in Angstrom and %s: %s)\n",
                t["file"].get<std::string>().c_str(), frames, frames == 1 ? "" : "s",
                format.c_str(), s.contains("simulated_time_s") ? "ps" : "cycles",
                format == "CHARMM DCD" ? "VMD, MDAnalysis, MDTraj" : "ASE, OVITO, VMD");
    std::string files;
    for (const auto& f : t["topology"]) files.append(files.empty() ? "" : ", ").append(f);
    std::printf("Topology: %s (the springs as bonds; docs/outputs.md)\n", files.c_str());
  }
  if (s.contains("observables"))
    std::printf("Observables: %s (CSV)\n", s["observables"].get<std::string>().c_str());
  if (s.contains("stopped_by"))
    std::printf("Stopped by %s at cycle %llu: the outputs hold what was written up to it.\n",
                s["stopped_by"].get<std::string>().c_str(), s["cycle"].get<unsigned long long>());
  if (s.contains("restart_file"))
    std::printf("Restart file: %s (go on with: tsg run %s --resume %s)\n",
                s["restart_file"].get<std::string>().c_str(), s["scene"].get<std::string>().c_str(),
                s["restart_file"].get<std::string>().c_str());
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
  cmd->add_option("--checkpoint", opt->settings.checkpoint,
                  "Restart file, written when the run ends or is stopped (Ctrl-C, SIGTERM, "
                  "SIGHUP) (default: SCENE.restart in --out)");
  cmd->add_option("--checkpoint-every", opt->settings.checkpoint_every,
                  "Also write it, with the outputs so far, every this many cycles");
  cmd->add_option("--resume", opt->settings.resume,
                  "Go on from this restart file (to --cycles or the scene's end), appending to "
                  "the outputs");
  cmd->callback([opt] {
    opt->settings.progress = !opt->quiet;
    if (opt->settings.checkpoint.empty())
      opt->settings.checkpoint = std::filesystem::path(opt->scene).stem().string() + ".restart";
    const Scene scene = load_scene(opt->scene, terminal_progress());
    const SceneResult r = run_scene(scene, opt->settings);
    print_summary(r.summary);
    write_json(opt->json, r.summary);
    if (r.stopped_by) throw RunStopped(128 + r.stopped_by);
  });
}

}  // namespace tsg
