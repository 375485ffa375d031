#include "session/run_to_end.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "io/atomic_file.h"
#include "io/xyz_trajectory.h"
#include "session/scene_run.h"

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

std::string resolve(const std::string& dir, const std::filesystem::path& p) {
  return (p.is_absolute() || dir.empty() ? p : std::filesystem::path(dir) / p).string();
}

}  // namespace

EndResult run_to_end(const Scene& scene, std::unique_ptr<Backend> backend, std::uint64_t cycles,
                     const std::string& out_dir, const Clock& clock,
                     const std::function<bool(const RunProgress&)>& progress) {
  if (!out_dir.empty()) std::filesystem::create_directories(out_dir);
  SceneRun run(scene, std::move(backend));
  Simulation& sim = run.simulation();

  std::unique_ptr<XyzTrajectory> trajectory;
  std::unique_ptr<AtomicOutput> observables;
  const SceneOutput& out = scene.output;
  if (!out.trajectory.empty())
    trajectory = std::make_unique<XyzTrajectory>(resolve(out_dir, out.trajectory),
                                                 scene.units.diameter_m);
  if (!out.observables.empty()) {
    observables = std::make_unique<AtomicOutput>(resolve(out_dir, out.observables));
    observables->write("cycle,time_s,kinetic_temperature,max_speed,contacts,capped_contacts\n");
  }
  RunReport last{};
  auto record = [&] {
    const std::uint64_t c = sim.cycle();
    const bool frame = trajectory && (c % out.trajectory_every == 0 || c == cycles);
    const bool row = observables && (c % out.observables_every == 0 || c == cycles);
    if (!frame && !row) return;
    const NodeState state = sim.state();
    if (frame) trajectory->frame(scene.system, state, c, scene.time_s(c));
    if (row) {
      const Observables o = observe(state, scene.system);
      char line[200];
      std::snprintf(line, sizeof line, "%llu,%.9g,%.9g,%.9g,%llu,%llu\n", (unsigned long long)c,
                    scene.time_s(c), o.kinetic_temperature, o.max_speed,
                    (unsigned long long)last.contacts, (unsigned long long)last.capped_contacts);
      observables->write(line);
    }
  };

  const double t0 = clock.now_s();
  EndResult result;
  result.backend = sim.backend().name();
  record();
  std::uint64_t chunk = 1;
  while (sim.cycle() < cycles) {
    // Stop at the next output cycle, in chunks of about a tenth of a second.
    std::uint64_t stop = std::min(cycles, sim.cycle() + chunk);
    for (std::uint64_t every : {out.trajectory_every, out.observables_every})
      stop = std::min(stop, (sim.cycle() / every + 1) * every);
    const double before = clock.now_s();
    const std::uint64_t before_cycle = sim.cycle();
    last = run.advance(stop - sim.cycle());
    result.total.cycles += last.cycles;
    result.total.contacts += last.contacts;
    result.total.capped_contacts += last.capped_contacts;
    result.total.neighbour_list_builds += last.neighbour_list_builds;
    record();
    const double took = clock.now_s() - before;
    if (took < 0.05 && stop - before_cycle == chunk)
      chunk = std::min<std::uint64_t>(chunk * 2, 1u << 20);
    if (took > 0.2 && chunk > 1) chunk /= 2;
    if (progress && !progress({sim.cycle(), cycles, clock.now_s() - t0}))
      throw std::runtime_error("interrupted at cycle " + std::to_string(sim.cycle()) +
                               "; no output was written");
  }
  result.wall_s = clock.now_s() - t0;
  if (trajectory) {
    trajectory->commit();
    result.trajectory = trajectory->path();
    result.trajectory_frames = trajectory->frames();
  }
  if (observables) {
    observables->commit();
    result.observables = observables->path();
  }
  result.final_state = sim.state();
  return result;
}

}  // namespace tsg
