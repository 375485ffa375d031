// tsg demo: a small built-in scene, run on the fast backend and checked against the reference.
#include <chrono>
#include <cstdio>

#include "app/jobs.h"
#include "backends/registry.h"
#include "core/simulation.h"
#include "model/chain_swarm.h"

namespace tsg {
namespace {

double mean_square_speed(const NodeState& s) {
  double sum = 0;
  for (const Vec3d& v : s.velocity) sum += dot(v, v);
  return sum / (3.0 * double(s.velocity.size()));
}

double max_distance(const NodeState& a, const NodeState& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.position.size(); ++i)
    d = std::max(d, norm(a.position[i] - b.position[i]));
  return d;
}

}  // namespace

void add_demo_command(CLI::App& app) {
  struct Options {
    std::string backend = "cpu";
    std::uint64_t cycles = 4000;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("demo", "Run the built-in demo scene and say what happened");
  cmd->add_option("--backend", opt->backend, "Backend to run on")->capture_default_str();
  cmd->add_option("--cycles", opt->cycles, "Cycles to run")->capture_default_str();
  cmd->callback([opt] {
    ChainSwarmParams scene;
    scene.chains = 64;
    scene.length = 32;
    scene.density = 0.3;
    Environment env;
    env.drag = 0.05;
    env.temperature = 1e-4;
    const System system = build_chain_swarm(scene);
    std::printf("Scene: %u bead-spring chains of %u particles (%zu nodes, %zu springs) in a cube "
                "of edge %.1f diameters, Brownian motion at kT = %g, drag %g.\n",
                scene.chains, scene.length, system.nodes.size(), system.springs.size(),
                chain_swarm_box(scene), env.temperature, env.drag);

    Simulation sim(system, make_backend(opt->backend), env);
    const auto t0 = std::chrono::steady_clock::now();
    const RunReport r = sim.run(opt->cycles);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("Ran %llu cycles on the %s backend in %.2f s (%.0f cycles/s, %.3g "
                "node-cycles/s); %.1f particle contacts per cycle, %llu capped in all.\n",
                (unsigned long long)r.cycles, sim.backend().name().c_str(), wall,
                double(r.cycles) / wall, double(r.cycles) * double(system.nodes.size()) / wall,
                double(r.contacts) / double(r.cycles), (unsigned long long)r.capped_contacts);
    std::printf("Kinetic temperature <v^2> per component: %.3g (target kT = %g).\n",
                mean_square_speed(sim.state()), env.temperature);

    const std::uint64_t check = 200;
    Simulation fast(system, make_backend(opt->backend), env);
    Simulation reference(system, make_backend("reference"), env);
    fast.run(check);
    reference.run(check);
    std::printf("Check: after %llu cycles from the same start and seed, the %s and reference "
                "backends differ by at most %.2g diameters.\n",
                (unsigned long long)check, fast.backend().name().c_str(),
                max_distance(fast.state(), reference.state()));
  });
}

}  // namespace tsg
