// The mechanics lab (the same JSON documents as the command line's, lab/lab_jobs.h), molecules
// (read, summarise, coarse-grain) and hands (recordings, procedural gestures, the haptic
// replay) from Python. Long jobs release the GIL.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "backends/registry.h"
#include "core/error.h"
#include "interact/haptic_device.h"
#include "interact/procedural_hand.h"
#include "interact/tracking.h"
#include "lab/lab_jobs.h"
#include "molecule/molecule_model.h"
#include "molecule/structure.h"
#include "python/bindings.h"
#include "python/convert.h"
#include "session/hands_replay.h"
#include "session/scene_backend.h"

namespace tsg::python {
namespace {

Units units_arg(py::handle h) {
  if (py::isinstance<Units>(h)) return h.cast<Units>();
  if (py::isinstance<py::str>(h)) {
    const std::string name = h.cast<std::string>();
    if (name == "microtubule") return microtubule_units();
    if (name == "molecule") return molecule_units();
    if (name == "simulation") return Units{};
    throw ParameterError(
        "units must be \"microtubule\", \"molecule\", \"simulation\" or a "
        "Units, got \"" +
        name + "\"");
  }
  throw ParameterError("units must be a preset name or a Units, got " + std::string(py::repr(h)));
}

TensegrityParams params_arg(py::handle h) {
  if (h.is_none()) return {};
  if (!py::isinstance<TensegrityParams>(h))
    throw ParameterError("params must be a TensegrityParams, got " + std::string(py::repr(h)));
  return h.cast<TensegrityParams>();
}

BackendFactory backend_arg(const std::string& name) {
  make_backend(name);  // an unknown name is refused now, naming the ones there are
  return [name] { return make_backend(name); };
}

template <class F>
py::object released(F&& job) {
  nlohmann::json doc;
  {
    py::gil_scoped_release free;
    doc = job();
  }
  return to_python(doc);
}

py::array_t<double> atom_positions(const Molecule& m) {
  py::array_t<double> a({py::ssize_t(m.atoms.size()), py::ssize_t(3)});
  auto w = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < m.atoms.size(); ++i)
    w(i, 0) = m.atoms[i].position.x, w(i, 1) = m.atoms[i].position.y,
         w(i, 2) = m.atoms[i].position.z;
  return a;
}

}  // namespace

void bind_lab(py::module_& m) {
  m.def(
      "bend",
      [](py::handle params, py::handle units, const std::string& method, const std::string& backend,
         std::optional<double> push, std::uint32_t pushed) {
        BendJob job{params_arg(params), units_arg(units), method, push, pushed};
        const BackendFactory b = backend_arg(backend);
        return released([&] { return bend_job(job, b); });
      },
      py::arg("params") = py::none(), py::arg("units") = "microtubule",
      py::arg("method") = "dynamic", py::arg("backend") = "cpu", py::arg("push") = py::none(),
      py::arg("pushed") = 0);
  m.def(
      "creep",
      [](py::handle params, py::handle units, const std::string& backend) {
        const TensegrityParams p = params_arg(params);
        const Units u = units_arg(units);
        const BackendFactory b = backend_arg(backend);
        return released([&] { return creep_job(p, u, b); });
      },
      py::arg("params") = py::none(), py::arg("units") = "microtubule", py::arg("backend") = "cpu");
  m.def(
      "calibrate",
      [](double ei, py::handle start, py::handle units, bool fix_anchor_distance, bool fix_length,
         bool overdamped, bool verify, const std::string& backend) {
        CalibrateJob job;
        job.ei = ei;
        job.request.start = params_arg(start);
        job.request.fix_anchor_distance = fix_anchor_distance;
        job.request.fix_length = fix_length;
        job.units = units_arg(units);
        job.overdamped = overdamped;
        job.verify = verify;
        const BackendFactory b = backend_arg(backend);
        return released([&] { return calibrate_job(job, b); });
      },
      py::arg("ei"), py::arg("start") = py::none(), py::arg("units") = "microtubule",
      py::arg("fix_anchor_distance") = false, py::arg("fix_length") = false,
      py::arg("overdamped") = false, py::arg("verify") = false, py::arg("backend") = "cpu");
  m.def(
      "stability",
      [](py::handle params, std::vector<double> k_aa, std::vector<double> k_ap, py::handle units,
         const std::string& backend) {
        const TensegrityParams p = params_arg(params);
        const Units u = units_arg(units);
        const BackendFactory b = backend_arg(backend);
        return released([&] { return stability_job(p, k_aa, k_ap, u, b); });
      },
      py::arg("params") = py::none(),
      py::arg("k_aa") = std::vector<double>{0.05, 0.1, 0.2, 0.3, 0.5, 0.8, 1.0, 1.5},
      py::arg("k_ap") = std::vector<double>{0.05, 0.1, 0.2, 0.3, 0.5, 0.6, 1.0, 1.5},
      py::arg("units") = "microtubule", py::arg("backend") = "cpu");
  m.def(
      "sweep",
      [](py::handle defaults, py::handle units) {
        SweepPlan plan = default_sweep_plan();
        if (!defaults.is_none()) plan.defaults = params_arg(defaults);
        const Units u = units_arg(units);
        return released([&] { return sweep_job(plan, u); });
      },
      py::arg("defaults") = py::none(), py::arg("units") = "microtubule");
  m.def("fit", [] { return released([] { return fit_job(); }); });
  m.def("backends", &backend_names, "The backends built into this module.");
  m.def(
      "backend_unavailable", [](const std::string& n) { return backend_unavailable(n); },
      "Why a backend cannot run on this machine; empty when it can.");

  py::class_<Atom>(m, "Atom")
      .def_readonly("chain", &Atom::chain)
      .def_readonly("residue", &Atom::residue)
      .def_readonly("name", &Atom::name)
      .def_readonly("element", &Atom::element)
      .def_readonly("sequence", &Atom::sequence)
      .def_readonly("hetero", &Atom::hetero)
      .def_property_readonly("position", [](const Atom& a) { return to_python(a.position); })
      .def_readonly("b_factor", &Atom::b_factor)
      .def_readonly("occupancy", &Atom::occupancy);
  py::class_<Molecule>(m, "Molecule", "A PDB / mmCIF structure's first model (gemmi).")
      .def_readonly("file", &Molecule::file)
      .def_readonly("atoms", &Molecule::atoms)
      .def_readonly("models", &Molecule::models)
      .def_readonly("dropped_altloc", &Molecule::dropped_altloc)
      .def_readonly("dropped_duplicates", &Molecule::dropped_duplicates)
      .def_readonly("dropped_hydrogens", &Molecule::dropped_hydrogens)
      .def_readonly("dropped_waters", &Molecule::dropped_waters)
      .def_property_readonly("positions", &atom_positions, "(atoms, 3) in Angstrom.")
      .def_property_readonly("b_factors",
                             [](const Molecule& mol) {
                               std::vector<double> b;
                               for (const Atom& a : mol.atoms) b.push_back(a.b_factor);
                               return py::array_t<double>(py::ssize_t(b.size()), b.data());
                             })
      .def("__len__", [](const Molecule& mol) { return mol.atoms.size(); });
  m.def(
      "read_molecule",
      [](const std::string& file, py::handle options) {
        const ReadOptions o = options.is_none() ? ReadOptions{} : options.cast<ReadOptions>();
        py::gil_scoped_release free;
        return read_molecule(file, o);
      },
      py::arg("file"), py::arg("options") = py::none(),
      "Reads the first model; ParameterError names the file and gemmi's reason.");
  m.def(
      "summarise",
      [](const Molecule& mol) {
        const MoleculeSummary s = summarise(mol);
        py::dict d;
        d["chains"] = s.chains;
        d["residues"] = s.residues;
        d["atoms"] = s.atoms;
        d["b_min"] = s.b_min;
        d["b_max"] = s.b_max;
        d["hetero_groups"] = s.hetero_groups;
        return d;
      },
      py::arg("molecule"));
  m.def(
      "coarse_grain",
      [](const Molecule& mol, py::handle params) {
        const MoleculeModelParams p = params.is_none() ? MoleculeModelParams{}
                                                       : params.cast<MoleculeModelParams>();
        CoarseModel c;
        {
          py::gil_scoped_release free;
          c = coarse_grain(mol, p);
        }
        py::list grains;
        for (const Grain& g : c.grains) {
          py::dict d;
          d["atoms"] = g.atoms;
          d["centre"] = to_python(g.centre);
          d["radius"] = g.radius;
          d["mean_b"] = g.mean_b;
          grains.append(d);
        }
        py::dict out;
        out["grains"] = grains;
        out["grain_of_atom"] = py::array_t<std::uint32_t>(py::ssize_t(c.grain_of_atom.size()),
                                                          c.grain_of_atom.data());
        out["contacts"] = c.contacts;
        return out;
      },
      py::arg("molecule"), py::arg("params") = py::none(),
      "k-means grains over position and B-factor (Angstrom), and the touching pairs.");

  m.def("gestures", &gesture_names, "The procedural gestures (procedural:NAME).");
  m.def(
      "record_gesture",
      [](const std::string& gesture, const std::string& file, double rate_hz) {
        const std::unique_ptr<TrackingSource> source = open_tracking_source("procedural:" +
                                                                            gesture);
        write_recording(file, record(*source, rate_hz));
      },
      py::arg("gesture"), py::arg("file"), py::arg("rate_hz") = 90.0,
      "Writes a hand recording of a procedural gesture (docs/haptics.md).");
  m.def(
      "recording_frames",
      [](const std::string& file) {
        const std::vector<RecordedFrame> frames = read_recording(file);
        py::list out;
        for (const RecordedFrame& f : frames) {
          py::dict d;
          d["time_s"] = f.time_s;
          d["hand"] = to_string(f.hand);
          d["tracked"] = f.tracked;
          py::list joints;
          for (const JointPose& j : f.skeleton) joints.append(to_python(j.position));
          d["joints"] = joints;
          out.append(d);
        }
        return out;
      },
      py::arg("file"), "A hand recording's frames: time, hand, tracked, the 26 joints (m).");
  m.def(
      "replay_hands",
      [](const Scene& scene, const std::string& recording, const std::string& device,
         const std::string& backend, std::uint64_t max_frames) {
        const std::unique_ptr<TrackingSource> source = open_tracking_source(recording);
        const std::unique_ptr<HapticDevice> dev = open_haptic_device(device);
        const std::string name = backend.empty() ? scene.backend : backend;
        std::unique_ptr<Backend> b = scene_backend(scene, name)();
        return released([&] {
          const HandsReplay r = replay_hands(scene, *source, std::move(b), dev.get(), max_frames,
                                             {});
          return summary_json(r, scene, scene.file.string(), recording, name, dev.get());
        });
      },
      py::arg("scene"), py::arg("recording"), py::arg("device") = "", py::arg("backend") = "",
      py::arg("max_frames") = 0,
      "The scene touched by recorded (or procedural:NAME) hands to the recording's end, "
      "driving a haptic device (a serial port, log:FILE, sim, or none): the summary of tsg "
      "haptics replay --json.");
}

}  // namespace tsg::python
