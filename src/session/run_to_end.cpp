#include "session/run_to_end.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "core/error.h"

#include "io/atomic_file.h"
#include "io/trajectory.h"
#include "scene/scene_topology.h"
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
                     const std::function<bool(const RunProgress&)>& progress,
                     const Checkpointing& checkpointing) {
  if (!out_dir.empty()) std::filesystem::create_directories(out_dir);
  const Checkpoint* resume = checkpointing.resume;
  const SceneOutput& out = scene.output;
  const std::string trajectory_file = out.trajectory.empty() ? ""
                                                             : resolve(out_dir, out.trajectory);
  const std::string observables_file = out.observables.empty() ? ""
                                                               : resolve(out_dir, out.observables);
  // Going on: the scene's system with the checkpoint's state, the outputs as they were then.
  Scene resumed;
  const CheckpointOutput* kept_trajectory = nullptr;
  const CheckpointOutput* kept_observables = nullptr;
  if (resume) {
    const std::string what = "restart file of " + resume->scene + " at cycle " +
                             std::to_string(resume->cycle);
    if (resume->state.position.size() != scene.system.nodes.size() ||
        resume->springs != scene.system.springs.size())
      throw ParameterError("the " + what + " is not of this scene (" +
                           std::to_string(resume->state.position.size()) + " nodes and " +
                           std::to_string(resume->springs) + " springs; the scene has " +
                           std::to_string(scene.system.nodes.size()) + " and " +
                           std::to_string(scene.system.springs.size()) + ")");
    if (resume->cycle > cycles)
      throw ParameterError("the " + what + " is past the run's end, cycle " +
                           std::to_string(cycles) + " (give --cycles beyond it)");
    for (const CheckpointOutput& o : resume->outputs) {
      if (o.file == trajectory_file) kept_trajectory = &o;
      if (o.file == observables_file) kept_observables = &o;
    }
    resumed = scene;
    resumed.system.nodes.position = resume->state.position;
    resumed.system.nodes.velocity = resume->state.velocity;
  }
  SceneRun run(resume ? resumed : scene, std::move(backend), resume ? resume->cycle : 0);
  Simulation& sim = run.simulation();

  std::unique_ptr<Trajectory> trajectory;
  std::unique_ptr<AtomicOutput> observables;
  EndResult result;
  if (!trajectory_file.empty()) {
    const Topology topology = scene_topology(scene);
    const KeptFrames kept{kept_trajectory ? kept_trajectory->bytes : 0,
                          kept_trajectory ? kept_trajectory->frames : 0};
    trajectory = open_trajectory(trajectory_file, topology, out.trajectory_every, 0,
                                 kept_trajectory ? &kept : nullptr);
    result.topology = write_topology_files(trajectory_file, scene.system, topology);
  }
  if (kept_observables) {
    observables = std::make_unique<AtomicOutput>(observables_file, kept_observables->bytes);
  } else if (!observables_file.empty()) {
    observables = std::make_unique<AtomicOutput>(observables_file);
    observables->write("cycle,time_s,kinetic_temperature,max_speed,contacts,capped_contacts\n");
  }
  RunReport last{};
  // How far each output goes at its last regular cycle (the end's extra frame and row not
  // counted): what a restart file keeps, so that a resumed run writes what one run would have.
  CheckpointOutput kept_frames{trajectory_file, trajectory ? trajectory->size() : 0,
                               trajectory ? trajectory->frames() : 0};
  CheckpointOutput kept_rows{observables_file, observables ? observables->size() : 0, 0};
  auto record = [&] {
    const std::uint64_t c = sim.cycle();
    const bool frame = trajectory && trajectory->takes(c) &&
                       (c % out.trajectory_every == 0 || c == cycles);
    const bool row = observables && (c % out.observables_every == 0 || c == cycles);
    if (!frame && !row) return;
    const auto keep = [&] {
      if (trajectory && c % out.trajectory_every == 0)
        kept_frames = {trajectory_file, trajectory->size(), trajectory->frames()};
      if (observables && c % out.observables_every == 0)
        kept_rows = {observables_file, observables->size(), 0};
    };
    const NodeState state = sim.state();
    if (frame) trajectory->frame(scene.system, state, c);
    if (row) {
      const Observables o = observe(state, scene.system);
      char line[200];
      std::snprintf(line, sizeof line, "%llu,%.9g,%.9g,%.9g,%llu,%llu\n", (unsigned long long)c,
                    scene.time_s(c), o.kinetic_temperature, o.max_speed,
                    (unsigned long long)last.contacts, (unsigned long long)last.capped_contacts);
      observables->write(line);
    }
    keep();
  };
  // The outputs so far under their names (whole frames and rows), and the restart file beside
  // them saying how far they go.
  auto save = [&](bool last_one) {
    Checkpoint c{scene.file.string(), sim.cycle(), scene.system.springs.size(), sim.state(), {}};
    if (last_one) {  // every output written out before any is renamed: all or none appear
      if (trajectory) trajectory->close();
      if (observables) observables->close();
    }
    if (trajectory) {
      last_one ? trajectory->commit() : trajectory->publish();
      c.outputs.push_back(kept_frames);
    }
    if (observables) {
      last_one ? observables->commit() : observables->publish();
      c.outputs.push_back(kept_rows);
    }
    if (!checkpointing.file.empty()) {
      result.checkpoint = resolve(out_dir, checkpointing.file);
      write_checkpoint(result.checkpoint, c);
    }
  };

  const double t0 = clock.now_s();
  result.backend = sim.backend().name();
  if (!resume) record();  // a resumed run's outputs have its first cycle already
  std::uint64_t chunk = 1;
  while (sim.cycle() < cycles) {
    // Stop at the next output cycle (and checkpoint), in chunks of about a tenth of a second.
    std::uint64_t stop = std::min(cycles, sim.cycle() + chunk);
    for (std::uint64_t every : {out.trajectory_every, out.observables_every, checkpointing.every})
      if (every) stop = std::min(stop, (sim.cycle() / every + 1) * every);
    const double before = clock.now_s();
    const std::uint64_t before_cycle = sim.cycle();
    auto advance = [&](std::uint64_t n) {
      last = run.advance(n);
      result.total.cycles += last.cycles;
      result.total.contacts += last.contacts;
      result.total.capped_contacts += last.capped_contacts;
      result.total.neighbour_list_builds += last.neighbour_list_builds;
    };
    // A row's contacts are those of its own cycle, whatever the chunks: its cycle runs alone.
    const bool row_due = observables && (stop % out.observables_every == 0 || stop == cycles);
    if (row_due && stop - sim.cycle() > 1) advance(stop - 1 - sim.cycle());
    advance(stop - sim.cycle());
    record();
    const double took = clock.now_s() - before;
    if (took < 0.05 && stop - before_cycle == chunk)
      chunk = std::min<std::uint64_t>(chunk * 2, 1u << 20);
    if (took > 0.2 && chunk > 1) chunk /= 2;
    if (progress && !progress({sim.cycle(), cycles, clock.now_s() - t0})) {
      result.stopped = true;
      break;
    }
    if (checkpointing.every && sim.cycle() % checkpointing.every == 0 && sim.cycle() < cycles)
      save(false);
  }
  result.wall_s = clock.now_s() - t0;
  save(true);
  if (trajectory) {
    result.trajectory = trajectory->path();
    result.trajectory_frames = trajectory->frames();
  }
  if (observables) result.observables = observables->path();
  result.final_state = sim.state();
  return result;
}

}  // namespace tsg
