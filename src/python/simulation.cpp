// Scenes and simulations from Python: Scene (load, parse, what it holds), Simulation (a scene's
// run on a backend: run with the GIL released and Ctrl-C between batches, live parameters,
// forces, traps, shapes, analyzers every N cycles), its state (copies, and numpy views of the
// backend's own arrays where they are in host memory), and the XYZ trajectory writer.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>

#include "core/error.h"
#include "io/trajectory.h"
#include "python/bindings.h"
#include "python/convert.h"
#include "scene/scene.h"
#include "scene/scene_topology.h"
#include "session/live_parameters.h"
#include "session/scene_backend.h"
#include "session/scene_run.h"

namespace tsg::python {
namespace {

using Array = py::array_t<double>;

Array rows(const std::vector<Vec3d>& v) {
  Array a({py::ssize_t(v.size()), py::ssize_t(3)});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < v.size(); ++i) m(i, 0) = v[i].x, m(i, 1) = v[i].y, m(i, 2) = v[i].z;
  return a;
}

Vec3d vec3(py::handle h, const char* what) {
  Vec3d v;
  from_python(h, v, what);
  return v;
}

template <class T>
py::array read_only(std::vector<T> values) {
  py::array a = py::array_t<T>(py::ssize_t(values.size()), values.data());
  a.attr("flags").attr("writeable") = false;
  return a;
}

class Simulation;

// A trajectory (io/trajectory.h: .xyz or .dcd, with its topology files) with a frame at every
// multiple of `every` and (XYZ) at the close; the file appears, whole, when it is closed.
class TrajectoryWriter {
 public:
  TrajectoryWriter(const std::string& path, std::uint64_t every, const Scene& scene,
                   std::uint64_t cycle)
      : every_(every) {
    if (every == 0) throw ParameterError("every must be >= 1, got 0");
    const Topology topology = scene_topology(scene);
    // The first frame: now, or the next multiple of `every`.
    out_ = open_trajectory(path, topology, every, (cycle + every - 1) / every * every);
    write_topology_files(path, scene.system, topology);
  }
  void frame(const Scene& scene, tsg::Simulation& sim) {
    if (!out_) throw ParameterError("the trajectory " + path_ + " is closed");
    if ((last_ && *last_ == sim.cycle()) || !out_->takes(sim.cycle())) return;
    out_->frame(scene.system, sim.state(), sim.cycle());
    last_ = sim.cycle();
  }
  void close(const Scene& scene, tsg::Simulation& sim) {
    if (!out_) return;
    frame(scene, sim);
    path_ = out_->path();
    frames_ = out_->frames();
    out_->commit();
    out_.reset();
  }
  std::uint64_t every() const { return every_; }
  std::uint64_t frames() const { return out_ ? out_->frames() : frames_; }
  std::string path() const { return out_ ? out_->path() : path_; }
  bool open() const { return bool(out_); }

 private:
  std::unique_ptr<Trajectory> out_;
  std::uint64_t every_;
  std::optional<std::uint64_t> last_;
  std::string path_;
  std::uint64_t frames_ = 0;
};

// What is called every `every` cycles: a Python callable (with the simulation) or a writer.
struct Analyzer {
  std::uint64_t id = 0, every = 1;
  py::object call;                           // callable(sim), or None
  std::shared_ptr<TrajectoryWriter> writer;  // or a trajectory
};

class Simulation {
 public:
  Simulation(const Scene& scene, const std::string& backend)
      : scene_(std::make_shared<const Scene>(scene)),
        run_(std::make_unique<SceneRun>(*scene_, scene_backend(*scene_, backend)())) {}

  tsg::Simulation& sim() { return run_->simulation(); }
  const Scene& scene() const { return *scene_; }

  void refuse_while_viewed(const char* what) const {
    if (views_ > 0)
      throw std::runtime_error(std::string("cannot ") + what +
                               " while a local snapshot is open: leave its with block first");
  }

  py::dict run(py::object self, std::uint64_t cycles) {
    refuse_while_viewed("run");
    const std::uint64_t end = sim().cycle() + cycles;
    RunReport total;
    reactions_.assign(sim().fixed_nodes().size(), {});
    while (sim().cycle() < end) {
      std::uint64_t stop = std::min(end, sim().cycle() + chunk_);
      for (const Analyzer& a : analyzers_)
        stop = std::min(stop, (sim().cycle() / a.every + 1) * a.every);
      const auto t0 = std::chrono::steady_clock::now();
      RunReport r;
      {
        py::gil_scoped_release free;
        r = run_->advance(stop - sim().cycle());
      }
      const double took =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      // Batches of about a tenth of a second: Ctrl-C is seen between them.
      if (took < 0.05) chunk_ = std::min<std::uint64_t>(chunk_ * 2, 1u << 20);
      if (took > 0.2 && chunk_ > 1) chunk_ /= 2;
      const std::vector<Vec3d> felt = sim().fixed_reactions();
      for (std::size_t i = 0; i < felt.size(); ++i) reactions_[i] += felt[i];
      total.cycles += r.cycles;
      total.contacts += r.contacts;
      total.capped_contacts += r.capped_contacts;
      total.neighbour_list_builds += r.neighbour_list_builds;
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      const std::vector<Analyzer> due = analyzers_;  // an analyzer may remove itself
      for (const Analyzer& a : due) {
        if (sim().cycle() % a.every != 0) continue;
        if (a.writer)
          a.writer->frame(*scene_, sim());
        else
          a.call(self);
      }
    }
    reaction_cycles_ = total.cycles;
    py::dict out;
    out["cycles"] = total.cycles;
    out["contacts"] = total.contacts;
    out["capped_contacts"] = total.capped_contacts;
    out["neighbour_list_builds"] = total.neighbour_list_builds;
    return out;
  }

  std::uint64_t add_analyzer(py::object call, std::shared_ptr<TrajectoryWriter> writer,
                             std::uint64_t every) {
    if (every == 0) throw ParameterError("every must be >= 1, got 0");
    analyzers_.push_back({++last_id_, every, std::move(call), std::move(writer)});
    return last_id_;
  }
  void remove_analyzer(std::uint64_t id) {
    std::erase_if(analyzers_, [id](const Analyzer& a) { return a.id == id; });
  }

  std::shared_ptr<TrajectoryWriter> write_trajectory(const std::string& path, std::uint64_t every) {
    auto w = std::make_shared<TrajectoryWriter>(path, every, *scene_, sim().cycle());
    if (sim().cycle() % every == 0) w->frame(*scene_, sim());
    add_analyzer(py::none(), w, every);
    return w;
  }
  void close(const std::shared_ptr<TrajectoryWriter>& w) {
    refuse_while_viewed("write a trajectory");
    w->close(*scene_, sim());
    std::erase_if(analyzers_, [&](const Analyzer& a) { return a.writer == w; });
  }

  void view(int delta) { views_ += delta; }

  // The fixed nodes and the force each felt, summed over the cycles of the last run().
  py::dict fixed_reactions() {
    py::dict out;
    out["nodes"] = read_only(sim().fixed_nodes());
    out["forces"] = rows(reactions_.empty() ? std::vector<Vec3d>(sim().fixed_nodes().size())
                                            : reactions_);
    out["cycles"] = reaction_cycles_;
    return out;
  }

 private:
  std::shared_ptr<const Scene> scene_;
  std::unique_ptr<SceneRun> run_;
  std::vector<Analyzer> analyzers_;
  std::vector<Vec3d> reactions_;  // per fixed node, over the last run()
  std::uint64_t reaction_cycles_ = 0;
  std::uint64_t last_id_ = 0, chunk_ = 1;
  int views_ = 0;
};

// `with sim.state.cpu_local_snapshot as s:` numpy arrays of the backend's own memory (cpu,
// reference): writes are what the next run starts from; running is refused while it is open.
// Where the state is not in host memory (cuda) the arrays are read-only copies.
struct LocalSnapshot {
  py::object owner;  // the Simulation
  bool open = false, in_place = false;
  py::object position = py::none(), velocity = py::none();
};

py::array view_of(const HostState& h, void* data, py::handle base) {
  const py::ssize_t b = h.bytes;
  if (h.bytes == 4)
    return py::array_t<float>({py::ssize_t(h.nodes), py::ssize_t(3)}, {3 * b, b},
                              static_cast<float*>(data), base);
  return py::array_t<double>({py::ssize_t(h.nodes), py::ssize_t(3)}, {3 * b, b},
                             static_cast<double*>(data), base);
}

struct State {
  py::object owner;  // the Simulation
};

Environment environment_arg(py::handle h) {
  if (!py::isinstance<Environment>(h)) throw ParameterError("environment must be an Environment");
  return h.cast<Environment>();
}

}  // namespace

void bind_simulation(py::module_& m) {
  py::class_<SceneObject>(m, "SceneObject", "One object of a built scene.")
      .def_readonly("name", &SceneObject::name)
      .def_readonly("type", &SceneObject::type)
      .def_property_readonly("id", [](const SceneObject& o) { return o.nodes.id; })
      .def_property_readonly(
          "particles", [](const SceneObject& o) { return read_only(o.nodes.particles); },
          "Its particles' node indices, in chain order.")
      .def_property_readonly(
          "anchor_sets",
          [](const SceneObject& o) {
            std::vector<std::uint32_t> flat;
            for (const auto& set : o.nodes.anchor_sets)
              flat.insert(flat.end(), set.begin(), set.end());
            py::array a = read_only(flat);
            return a.attr("reshape")(py::make_tuple(o.nodes.anchor_sets.size(), 4));
          },
          "Tensegrity objects: the four anchors of each set along the axis (node indices).")
      .def_property_readonly(
          "springs",
          [](const SceneObject& o) {
            return py::make_tuple(o.nodes.first_spring,
                                  o.nodes.first_spring + o.nodes.spring_count);
          },
          "Its springs: the range [first, end) of the system's springs.")
      .def_property_readonly("shapes", &SceneObject::shape_names)
      .def_readonly("params", &SceneObject::params,
                    "Tensegrity objects: the parameters it was built from (EI calibrated).")
      .def_readonly("b_factor", &SceneObject::b_factor)
      .def("__repr__", [](const SceneObject& o) {
        return "<SceneObject " + o.name + " (" + o.type + "), " +
               std::to_string(o.nodes.particles.size()) + " particles>";
      });

  py::class_<Scene, std::shared_ptr<Scene>>(
      m, "Scene",
      "A built scene (docs/scenes.md): units, environment, the system of nodes and springs, "
      "objects, loads, traps, shape triggers, outputs and run length.")
      .def_static(
          "load",
          [](const std::string& path, py::object progress) {
            SceneProgress tell;
            if (!progress.is_none())
              tell = [progress](const std::string& step) {
                py::gil_scoped_acquire gil;
                progress(step);
              };
            py::gil_scoped_release free;
            return std::make_shared<Scene>(load_scene(path, tell));
          },
          py::arg("path"), py::arg("progress") = py::none(),
          "Reads and builds a scene file; progress(step) is told of calibrations and k-means. "
          "SceneError names file, line and column.")
      .def_static(
          "parse",
          [](const std::string& text, const std::string& name) {
            py::gil_scoped_release free;
            return std::make_shared<Scene>(parse_scene(text, name));
          },
          py::arg("text"), py::arg("name") = "<string>",
          "Builds a scene from TOML text; `name` stands for the file in messages.")
      .def_property_readonly("file", [](const Scene& s) { return s.file.string(); })
      .def_readonly("units", &Scene::units)
      .def_readwrite("environment", &Scene::environment,
                     "The environment a Simulation made from this scene starts with.")
      .def_readwrite("cycles", &Scene::cycles, "[run] cycles: the run's length")
      .def_readwrite("backend", &Scene::backend, "[run] backend")
      .def_readwrite("threads", &Scene::threads, "[run] threads (0: every core)")
      .def_readonly("objects", &Scene::objects)
      .def_property_readonly("node_count", [](const Scene& s) { return s.system.nodes.size(); })
      .def_property_readonly("particle_count",
                             [](const Scene& s) { return s.system.particle_count(); })
      .def_property_readonly("spring_count", [](const Scene& s) { return s.system.springs.size(); })
      .def_property_readonly(
          "positions", [](const Scene& s) { return rows(s.system.nodes.position); },
          "Initial node positions (copy, diameters), shape (nodes, 3).")
      .def_property_readonly("radius",
                             [](const Scene& s) { return read_only(s.system.nodes.radius); })
      .def_property_readonly("fixed",
                             [](const Scene& s) { return read_only(s.system.nodes.fixed); })
      .def_property_readonly(
          "object", [](const Scene& s) { return read_only(s.system.nodes.object); },
          "Each node's object id.")
      .def_property_readonly(
          "is_particle",
          [](const Scene& s) {
            std::vector<std::uint8_t> p;
            for (NodeKind k : s.system.nodes.kind) p.push_back(k == NodeKind::particle);
            return read_only(p);
          },
          "1 for particles, 0 for the invisible anchors.")
      .def("time_s", &Scene::time_s, py::arg("cycle"),
           "The physical time of a cycle count (the overdamped time step or the units' cycle).")
      .def(
          "object_named",
          [](const Scene& s, const std::string& name) -> const SceneObject& {
            for (const SceneObject& o : s.objects)
              if (o.name == name) return o;
            throw ParameterError("no object named '" + name + "'");
          },
          py::return_value_policy::reference_internal)
      .def("__repr__", [](const Scene& s) {
        return "<Scene " + s.file.string() + ": " + std::to_string(s.objects.size()) +
               " objects, " + std::to_string(s.system.nodes.size()) + " nodes, " +
               std::to_string(s.system.springs.size()) + " springs>";
      });

  py::class_<TrajectoryWriter, std::shared_ptr<TrajectoryWriter>>(
      m, "TrajectoryWriter",
      "An extended XYZ trajectory (ASE, OVITO and MDAnalysis read it): a frame every `every` "
      "cycles and one at the close; the file appears whole when closed (with-block or close()).")
      .def_property_readonly("every", &TrajectoryWriter::every)
      .def_property_readonly("frames", &TrajectoryWriter::frames)
      .def_property_readonly("path", &TrajectoryWriter::path)
      .def_property_readonly("open", &TrajectoryWriter::open);

  py::class_<LocalSnapshot>(m, "LocalSnapshot",
                            "The backend's state in place (see State.cpu_local_snapshot).")
      .def(
          "__enter__",
          [](LocalSnapshot& s) -> LocalSnapshot& {
            auto& owner = s.owner.cast<Simulation&>();
            if (s.open) throw std::runtime_error("this snapshot is already open");
            std::optional<HostState> h = owner.sim().host_state();
            if (h) {
              s.position = view_of(*h, h->position, s.owner);
              s.velocity = view_of(*h, h->velocity, s.owner);
              s.in_place = true;
            } else {
              const NodeState st = owner.sim().state();
              py::array p = rows(st.position), v = rows(st.velocity);
              p.attr("flags").attr("writeable") = false;
              v.attr("flags").attr("writeable") = false;
              s.position = p, s.velocity = v;
              s.in_place = false;
            }
            s.open = true;
            owner.view(+1);
            return s;
          },
          py::return_value_policy::reference_internal)
      .def("__exit__",
           [](LocalSnapshot& s, py::args) {
             if (!s.open) return false;
             s.open = false;
             s.owner.cast<Simulation&>().view(-1);
             s.position = py::none();
             s.velocity = py::none();
             return false;
           })
      .def_property_readonly(
          "position", [](const LocalSnapshot& s) { return s.position; },
          "(nodes, 3) positions in diameters, the backend's precision.")
      .def_property_readonly(
          "velocity", [](const LocalSnapshot& s) { return s.velocity; },
          "(nodes, 3) velocities in diameters per cycle.")
      .def_readonly("in_place", &LocalSnapshot::in_place,
                    "True: views of the backend's memory (writes count); False: read-only "
                    "copies (cuda).");

  py::class_<State>(m, "State", "A simulation's nodes: positions, velocities, snapshots.")
      .def_property_readonly(
          "positions",
          [](const State& s) { return rows(s.owner.cast<Simulation&>().sim().state().position); },
          "(nodes, 3) positions in diameters, float64 (a copy).")
      .def_property_readonly(
          "velocities",
          [](const State& s) { return rows(s.owner.cast<Simulation&>().sim().state().velocity); },
          "(nodes, 3) velocities in diameters per cycle, float64 (a copy).")
      .def_property_readonly(
          "cpu_local_snapshot", [](const State& s) { return LocalSnapshot{s.owner}; },
          "with sim.state.cpu_local_snapshot as snap: snap.position and snap.velocity are numpy "
          "views of the backend's own arrays (cpu: float32, reference: float64); a write is what "
          "the next run starts from; running is refused while it is open. On cuda they are "
          "read-only copies. Do not keep the arrays past the with block.")
      .def_property_readonly("node_count", [](const State& s) {
        return s.owner.cast<Simulation&>().scene().system.nodes.size();
      });

  py::class_<Simulation>(
      m, "Simulation",
      "A scene running on a backend (docs/python.md). Cycles run with the GIL released, in "
      "batches of about 0.1 s: Ctrl-C stops a run between two batches (KeyboardInterrupt).")
      .def(py::init([](const Scene& scene, const std::string& backend) {
             return std::make_unique<Simulation>(scene, backend);
           }),
           py::arg("scene"), py::arg("backend") = "",
           "backend: reference, cpu or cuda (empty: the scene's [run] backend).")
      .def_property_readonly("scene", [](Simulation& s) { return s.scene(); })
      .def_property_readonly("cycle", [](Simulation& s) { return s.sim().cycle(); })
      .def_property_readonly(
          "time_s", [](Simulation& s) { return s.scene().time_s(s.sim().cycle()); },
          "The physical time since the start (seconds).")
      .def_property_readonly("backend", [](Simulation& s) { return s.sim().backend().name(); })
      .def_property_readonly("device", [](Simulation& s) { return s.sim().backend().device(); })
      .def(
          "run",
          [](py::object self, std::uint64_t cycles) {
            return self.cast<Simulation&>().run(self, cycles);
          },
          py::arg("cycles"),
          "Runs `cycles` cycles (shape triggers and trap releases at their cycles, analyzers at "
          "theirs). Returns the run's counters. NumericalError names the first bad node.")
      .def_property(
          "environment", [](Simulation& s) { return s.sim().environment(); },
          [](Simulation& s, py::handle env) { s.sim().set_environment(environment_arg(env)); },
          "A copy; assign an Environment to change it from the next cycle (validated).")
      .def(
          "set_environment",
          [](Simulation& s, const py::kwargs& kw) {
            Environment env = s.sim().environment();
            for (auto [key, value] : kw) set_field(env, key.cast<std::string>(), value);
            s.sim().set_environment(env);
          },
          "Changes environment keys from the next cycle: sim.set_environment(temperature=1e-4).")
      .def(
          "set_parameter",
          [](Simulation& s, const std::string& object, const std::string& key, double value) {
            set_object_parameter(s.sim(), s.scene(), object, key, value);
          },
          py::arg("object"), py::arg("key"), py::arg("value"),
          "A live parameter (k_pp, k_aa, k_ap) of every tensegrity object named `object`, from "
          "the next cycle.")
      .def(
          "set_shape",
          [](Simulation& s, const std::string& object, const std::string& shape) {
            set_shape(s.sim(), s.scene(), object, shape);
          },
          py::arg("object"), py::arg("shape"),
          "Every object named `object` takes the rest lengths of its shape `shape`.")
      .def(
          "set_force",
          [](Simulation& s, std::uint32_t node, py::handle f) {
            s.sim().set_force(node, vec3(f, "force"));
          },
          py::arg("node"), py::arg("force"), "A constant force on one node (simulation units).")
      .def("clear_forces", [](Simulation& s) { s.sim().clear_forces(); })
      .def_property_readonly(
          "forces",
          [](Simulation& s) {
            std::vector<Vec3d> f = s.sim().forces();
            if (f.empty()) f.assign(s.scene().system.nodes.size(), {});
            return rows(f);
          },
          "The constant force on each node (copy), shape (nodes, 3).")
      .def(
          "add_trap",
          [](Simulation& s, std::uint32_t node, py::handle target, double k) {
            return s.sim().add_trap(node, vec3(target, "target"), k);
          },
          py::arg("node"), py::arg("target"), py::arg("stiffness"),
          "A trap spring pulling `node` towards `target`; returns its handle.")
      .def(
          "move_trap",
          [](Simulation& s, std::size_t trap, py::handle target) {
            s.sim().move_trap(trap, vec3(target, "target"));
          },
          py::arg("trap"), py::arg("target"))
      .def(
          "set_trap",
          [](Simulation& s, std::size_t trap, py::handle target, double k) {
            s.sim().set_trap(trap, vec3(target, "target"), k);
          },
          py::arg("trap"), py::arg("target"), py::arg("stiffness"))
      .def(
          "remove_trap", [](Simulation& s, std::size_t trap) { s.sim().remove_trap(trap); },
          py::arg("trap"))
      .def("fixed_reactions", &Simulation::fixed_reactions,
           "The fixed nodes (nodes), the spring and contact force each felt summed over the "
           "cycles of the last run() (forces, (fixed, 3)) and those cycles: forces / cycles is "
           "the mean force a clamp held or a hand pressed with.")
      .def(
          "add_analyzer",
          [](Simulation& s, py::object call, std::uint64_t every) {
            if (!PyCallable_Check(call.ptr())) throw ParameterError("analyzer must be callable");
            return s.add_analyzer(call, nullptr, every);
          },
          py::arg("analyzer"), py::arg("every"),
          "Calls analyzer(sim) after every cycle that is a multiple of `every`; returns an id.")
      .def("remove_analyzer", [](Simulation& s, std::uint64_t id) { s.remove_analyzer(id); })
      .def("write_trajectory", &Simulation::write_trajectory, py::arg("path"),
           py::arg("every") = 100,
           "A trajectory, .xyz (extended XYZ) or .dcd (CHARMM DCD), in Angstrom and ps, with "
           "its topology beside it (.psf, .pdb): a frame now (when the cycle is a multiple of "
           "`every`), every `every` cycles, and (XYZ) at close_trajectory(); what tsg run "
           "writes for the same scene.")
      .def("close_trajectory", &Simulation::close)
      .def_property_readonly(
          "state", [](py::object self) { return State{self}; },
          "The nodes' state: copies, and the local snapshot's views.");
}

}  // namespace tsg::python
