// The parameter tables as Python classes, generated from the tables themselves: one property per
// field (the TOML key), with its unit, range and default in the docstring, checked on every set;
// keyword construction, equality, repr, to_dict and a `fields` list for tools.
#include <pybind11/stl.h>

#include "python/bindings.h"

#include "core/environment.h"
#include "core/units.h"
#include "interact/grab.h"
#include "interact/haptic_rendering.h"
#include "interact/particle_hand.h"
#include "model/spring_compound.h"
#include "model/tensegrity.h"
#include "molecule/molecule_model.h"
#include "molecule/structure.h"
#include "python/convert.h"

namespace tsg::python {
namespace {

TSG_MEMBER_ACCESS_BEGIN
template <class S>
std::string field_doc(const Field<S>& f) {
  static const S defaults{};
  std::string doc = f.doc;
  std::string unit = *f.unit ? std::string(f.unit) : "dimensionless";
  std::string detail = unit;
  const std::string range = f.range.text();
  with_member(f, defaults, [&](const auto& v) {
    using T = std::decay_t<decltype(v)>;
    if constexpr (!std::is_same_v<T, std::string> && !std::is_same_v<T, bool> &&
                  !std::is_same_v<T, Indices>)
      if (range != "finite") detail += "; " + range;
    if (!f.choices.empty()) {
      detail += "; one of";
      for (const std::string& c : f.choices) detail += " \"" + c + "\"";
    }
    detail += f.required ? "; required" : "; default " + value_text(v);
  });
  return doc + " (" + detail + ")";
}

template <class S>
py::list field_list() {
  static const S defaults{};
  py::list out;
  for (const Field<S>& f : parameters<S>().fields) {
    py::dict d;
    d["key"] = f.key;
    d["unit"] = f.unit;
    d["range"] = f.range.text();
    d["min"] = f.range.min;
    d["max"] = f.range.max;
    d["choices"] = py::cast(f.choices);
    d["required"] = f.required;
    with_member(f, defaults, [&](const auto& v) { d["default"] = to_python(v); });
    d["doc"] = f.doc;
    out.append(d);
  }
  return out;
}

template <class S>
py::class_<S> bind_table(py::module_& m, const char* name, const char* summary) {
  std::string doc = summary;
  doc.append("\n\nThe keys of the scene files' table '")
      .append(parameters<S>().name)
      .append("' (docs/scenes.md), as attributes:\n");
  for (const Field<S>& f : parameters<S>().fields)
    doc.append("\n").append(f.key).append(": ").append(field_doc(f));
  py::class_<S> c(m, name, py::dynamic_attr(), doc.c_str());
  c.def(py::init([](const py::kwargs& kwargs) {
          S s{};
          for (auto [key, value] : kwargs)
            set_field(s, py::str(key).template cast<std::string>(), value);
          return s;
        }),
        "Every field at its default, the keyword arguments set (checked as each attribute is).");
  for (const Field<S>& f : parameters<S>().fields) {
    const Field<S>* field = &f;
    c.def_property(
        f.key,
        [field](const S& s) {
          return with_member(*field, s, [](const auto& v) { return to_python(v); });
        },
        [field](S& s, py::handle value) { set_field(s, field->key, value); }, field_doc(f).c_str());
  }
  c.def("to_dict", &fields_dict<S>, "Every field as {key: value}.");
  c.def("copy", [](const S& s) { return s; });
  c.def("__copy__", [](const S& s) { return s; });
  c.def("__deepcopy__", [](const S& s, py::handle) { return s; });
  c.def("__eq__", [](const S& a, py::handle b) {
    if (!py::isinstance<S>(b)) return false;
    return fields_dict(a).equal(fields_dict(b.cast<const S&>()));
  });
  c.def("__repr__", [name](const S& s) {
    std::string out = std::string(name) + "(";
    bool first = true;
    for (const Field<S>& f : parameters<S>().fields)
      with_member(f, s, [&](const auto& v) {
        out += (first ? "" : ", ") + std::string(f.key) + "=" + std::string(py::repr(to_python(v)));
        first = false;
      });
    return out + ")";
  });
  c.def(
      "toml", [](const S& s) { return toml_lines(s); },
      "The fields as 'key = value' lines of a scene file.");
  c.def_property_readonly_static(
      "fields", [](py::handle) { return field_list<S>(); },
      "Each field: key, unit, range, min, max, choices, required, "
      "default, doc.");
  c.def_property_readonly_static(
      "table", [](py::handle) { return parameters<S>().name; },
      "Where the keys live in a scene file.");
  return c;
}
TSG_MEMBER_ACCESS_END

}  // namespace

void bind_parameters(py::module_& m) {
  bind_table<Environment>(m, "Environment", "The dynamics and the world the objects are in.");
  bind_table<Units>(m, "Units", "What one length, mass and cycle are in SI.")
      .def_readonly("name", &Units::name)
      .def("length_m", &Units::length_m, py::arg("diameters"))
      .def("time_s", &Units::time_s, py::arg("cycles"))
      .def("force_n", &Units::force_n, py::arg("force"))
      .def("energy_j", &Units::energy_j, py::arg("energy"))
      .def("flexural_rigidity_si", &Units::flexural_rigidity_si, py::arg("ei_sim"),
           "Eq. 26: EI = EI_sim m d^3 / t_cycle^2, in N m^2.");
  bind_table<TensegrityParams>(m, "TensegrityParams",
                               "A tensegrity filament: springs, anchor sets and formation.");
  bind_table<SpringCompoundParams>(m, "SpringCompoundParams",
                                   "The baseline: lattice points joined within a cutoff.");
  bind_table<MoleculeModelParams>(m, "MoleculeModelParams",
                                  "A molecule's model: atomic elastic network or coarse grains.");
  bind_table<ReadOptions>(m, "ReadOptions", "What is kept when a PDB / mmCIF file is read.");
  bind_table<HandConfig>(m, "HandConfig", "Particle hands: size, particles per bone.");
  bind_table<GrabConfig>(m, "GrabConfig", "Grabbing with pinch and fist.");
  bind_table<HapticMapping>(m, "HapticMapping", "Contact to glove feedback.");
}

}  // namespace tsg::python
