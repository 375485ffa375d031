// tsg demo: the thesis's 128-microtubule Brownian swarm and a cantilever bend of one
// microtubule, from the example scenes, with their outputs; then a check of the fast backend
// against the reference.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "app/jobs.h"
#include "app/replay_hands.h"
#include "app/run_scene.h"
#include "backends/registry.h"
#include "measure/bend.h"
#include "measure/parity.h"
#include "model/chain_swarm.h"
#include "view/render.h"
#include "view/viewer.h"

namespace tsg {
namespace {

// The bend: end deflection under the scene's load and the flexural rigidity it implies by the
// cantilever equation (thesis Eq. 25-26), and how much the deflection still changed at the end.
void bend(const RunSettings& settings) {
  const Scene scene = load_scene(std::string(TSG_EXAMPLES_DIR) + "/cantilever.toml");
  const SceneObject& mt = scene.objects.at(0);
  RunSettings early = settings;
  early.cycles = std::uint64_t(0.9 * double(settings.cycles.value_or(scene.cycles)));
  early.out_dir = settings.out_dir + "/.bend_check";  // a shorter run, to see the creep left
  early.progress = false;
  const SceneResult before = run_scene(scene, early);
  std::filesystem::remove_all(early.out_dir);
  const SceneResult r = run_scene(scene, settings);
  print_summary(r.summary);

  const std::uint32_t tip = mt.nodes.particles.back(), root = mt.nodes.particles.front();
  const double y = r.final_state.position[tip].y - scene.system.nodes.position[tip].y;
  const double y_early = before.final_state.position[tip].y - scene.system.nodes.position[tip].y;
  const double length = scene.system.nodes.position[tip].x - scene.system.nodes.position[root].x;
  double force = 0;
  std::size_t pushed = 0;
  for (const Vec3d& f : scene.loads) {
    force += f.y;
    pushed += f.y != 0;
  }
  const double ei_sim = cantilever_ei(force, length, y);
  std::printf(
      "Bend: %zu end particles pushed by %.3g each; end deflection y(L) = %.4g diameters "
      "(%.3g m), L = %.0f diameters.\n",
      pushed, force / double(pushed), y, scene.units.length_m(y), length);
  std::printf(
      "Flexural rigidity by the cantilever equation: EI_sim = %.4g, EI = %.3g N m^2 "
      "(%s units); y(L) still changed by %.2g %% over the last 10 %% of the run.\n",
      ei_sim, scene.units.flexural_rigidity_si(ei_sim), scene.units.name.c_str(),
      100 * (y - y_early) / y);
}

}  // namespace

void add_demo_command(CLI::App& app) {
  struct Options {
    RunSettings settings;
    std::uint64_t swarm_cycles = 1000;
    std::optional<std::uint64_t> bend_cycles;
    std::optional<std::uint64_t> view_frames;
  };
  auto opt = std::make_shared<Options>();
  opt->settings.out_dir = "out/demo";
  CLI::App* cmd = app.add_subcommand(
      "demo",
      "Run the 128-microtubule swarm, a cantilever bend and a hand push, say what happened, "
      "and open the viewer");
  cmd->add_option("--backend", opt->settings.backend, "Backend to run on (default: cpu)");
  cmd->add_option("--out", opt->settings.out_dir, "Folder for the outputs")->capture_default_str();
  cmd->add_option("--swarm-cycles", opt->swarm_cycles, "Cycles of the swarm")
      ->capture_default_str();
  cmd->add_option("--bend-cycles", opt->bend_cycles, "Cycles of the bend (default: the scene's)");
  cmd->add_option("--view-frames", opt->view_frames,
                  "Close the viewer after this many frames (default: when you close it)");
  cmd->callback([opt] {
    std::printf("== The thesis's performance scene: 128 Brownian microtubules ==\n");
    RunSettings swarm = opt->settings;
    swarm.cycles = opt->swarm_cycles;
    print_summary(
        run_scene(load_scene(std::string(TSG_EXAMPLES_DIR) + "/mt_swarm_128.toml"), swarm).summary);

    std::printf("\n== A cantilever bend of one microtubule (examples/cantilever.toml) ==\n");
    RunSettings bending = opt->settings;
    bending.cycles = opt->bend_cycles;
    bend(bending);

    std::printf("\n== Check of the fast backend against the reference ==\n");
    ChainSwarmParams chains;
    chains.chains = 16;
    chains.length = 32;
    chains.density = 0.3;
    Environment env;
    env.temperature = 1e-4;
    const System system = build_chain_swarm(chains);
    const std::string backend = opt->settings.backend.empty() ? "cpu" : opt->settings.backend;
    const std::uint64_t check = 200;
    const double apart = backend_divergence(system, env, check, make_backend(backend),
                                            make_backend("reference"));
    std::printf(
        "%zu bead-spring chain particles with contacts and Brownian forces: after %llu "
        "cycles from the same start and seed, %s and reference differ by at most %.2g "
        "diameters.\n",
        system.nodes.size(), (unsigned long long)check, backend.c_str(), apart);
    std::printf(
        "\nOpen the trajectories in OVITO or VMD; run your own scene with "
        "./tsg run SCENE.toml (see docs/scenes.md).\n");

    std::printf(
        "\n== A recorded hand pushes a microtubule; the glove's commands go to a "
        "simulated stick (docs/haptics.md) ==\n");
    const std::string hands_scene = std::string(TSG_EXAMPLES_DIR) + "/hands_push.toml";
    print_replay_summary(replay_hands(load_scene(hands_scene), hands_scene,
                                      std::string(TSG_EXAMPLES_DIR) + "/recordings/hand_push.hands",
                                      "sim", opt->settings.backend, 0));
    std::printf(
        "With the glove's MONOSTICK plugged in: ./tsg haptics replay RECORDING SCENE "
        "--device /dev/ttyUSB0\n");

    std::printf("\n== The swarm in the viewer (docs/viewer.md) ==\n");
    const std::string scene_file = std::string(TSG_EXAMPLES_DIR) + "/mt_swarm_128.toml";
    const Scene scene = load_scene(scene_file);
    try {
      ViewerOptions view;
      view.settings.backend = opt->settings.backend;
      view.settings.out_dir = opt->settings.out_dir;
      view.frames = opt->view_frames;
      if (std::getenv("DISPLAY") || std::getenv("WAYLAND_DISPLAY")) {
        std::printf(
            "Drag a filament with the left mouse button, orbit on empty space, pan with "
            "the right button, zoom with the wheel; the panel changes parameters live.\n");
        std::fflush(stdout);
      }
      const ViewerResult r = run_viewer(scene, view);
      std::printf("The viewer showed %llu frames (%llu cycles).\n", (unsigned long long)r.frames,
                  (unsigned long long)r.cycle);
    } catch (const DisplayError& e) {
      RenderOptions render;
      render.settings.backend = opt->settings.backend;
      render.out = opt->settings.out_dir + "/mt_swarm_128.png";
      render.frames = 10;
      const RenderResult r = render_scene(scene, render);
      std::printf(
          "No viewer: %s.\nRendered the swarm without a display instead: %s (%dx%d, "
          "%s).\nOn a machine with a display, open the viewer with: ./tsg view %s\n",
          e.what(), r.pictures.front().c_str(), render.width, render.height, r.gl.c_str(),
          scene_file.c_str());
    }
  });
}

}  // namespace tsg
