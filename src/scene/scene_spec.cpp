#include "scene/scene_spec.h"

#include "core/environment.h"

namespace tsg {

template <>
const ParameterTable<UnitsPreset>& parameters<UnitsPreset>() {
  static const ParameterTable<UnitsPreset> table{
      "units",
      {{"preset",
        &UnitsPreset::preset,
        "",
        any_finite,
        "the starting point the other keys change: simulation (every scale 1), microtubule (24 "
        "nm, 44.44 ns per cycle), molecule (3.4 Angstrom)",
        {"simulation", "microtubule", "molecule"}}}};
  return table;
}

template <>
const ParameterTable<Scene>& parameters<Scene>() {
  static const ParameterTable<Scene> table{
      "run",
      {{"cycles", &Scene::cycles, "cycles", non_negative, "length of `tsg run`"},
       {"backend", &Scene::backend, "", any_finite, "reference, cpu or cuda (tsg backends)"},
       {"threads", &Scene::threads, "", non_negative, "cpu threads; 0: chosen for the size"}}};
  return table;
}

template <>
const ParameterTable<SceneOutput>& parameters<SceneOutput>() {
  using O = SceneOutput;
  static const ParameterTable<O> table{
      "output",
      {{"trajectory", &O::trajectory, "", any_finite,
        "NAME.xyz (extended XYZ) or NAME.dcd (CHARMM DCD), in Angstrom and ps, with NAME.psf "
        "and NAME.pdb beside it (docs/outputs.md); relative to --out; empty: none"},
       {"trajectory_every", &O::trajectory_every, "cycles", at_least_one, "between frames"},
       {"observables", &O::observables, "", any_finite,
        "CSV of cycle, time_s, kinetic_temperature, max_speed, contacts, capped_contacts (the "
        "pairs touching in that cycle)"},
       {"observables_every", &O::observables_every, "cycles", at_least_one, "between rows"}}};
  return table;
}

template <>
const ParameterTable<ObjectCommon>& parameters<ObjectCommon>() {
  using C = ObjectCommon;
  static const ParameterTable<C> table{
      "object",
      {{"name", &C::name, "", any_finite, "unique; copies of a placement share it", {}, true},
       {"type", &C::type, "", any_finite, "tensegrity, spring_compound or molecule"},
       {"fix_anchor_sets", &C::fix_anchor_sets, "", any_finite,
        "anchor sets held fixed (indices, -1: the last)"},
       {"fix_particles", &C::fix_particles, "", any_finite, "particles held fixed (indices)"},
       {"b_factor", &C::b_factor, "Angstrom^2", non_negative,
        "what a haptic finger feels on an object without atoms"}}};
  return table;
}

template <>
const ParameterTable<PlacementSpec>& parameters<PlacementSpec>() {
  using P = PlacementSpec;
  static const ParameterTable<P> table{
      "object: placement",
      {{"placement",
        &P::placement,
        "",
        any_finite,
        "explicit, lattice or random",
        {"explicit", "lattice", "random"}},
       {"origin", &P::origin, "diameters", coordinate, "first particle (explicit, lattice)"},
       {"direction", &P::direction, "", any_finite, "axis (explicit, lattice)"},
       {"path", &P::path, "diameters", coordinate,
        "explicit tensegrity: a polyline (or smooth curve) to follow instead of a straight line"},
       {"smooth", &P::smooth, "", any_finite, "path: a smooth curve through its points"},
       {"lattice_count", &P::lattice_count, "copies", at_least_one,
        "lattice: copies along x, y, z"},
       {"lattice_spacing", &P::lattice_spacing, "diameters", coordinate,
        "lattice: between the copies' origins along x, y, z"},
       {"count", &P::count, "copies", at_least_one, "random: how many"},
       {"box_min", &P::box_min, "diameters", coordinate, "random: every particle inside the box"},
       {"box_max", &P::box_max, "diameters", coordinate, "random: the box's other corner"},
       {"placement_seed", &P::placement_seed, "", non_negative, "random: positions and turns"}}};
  return table;
}

template <>
const ParameterTable<LoadSpec>& parameters<LoadSpec>() {
  static const ParameterTable<LoadSpec> table{
      "object.load",
      {{"end_particles", &LoadSpec::end_particles, "particles", at_least_one,
        "the last particles of the object that carry the force"},
       {"force", &LoadSpec::force, "force", any_finite, "on each of them, every cycle"}}};
  return table;
}

template <>
const ParameterTable<ShapeSpec>& parameters<ShapeSpec>() {
  static const ParameterTable<ShapeSpec> table{
      "object.shape",
      {{"name", &ShapeSpec::name, "", any_finite, "the shape's own name (not 'initial')", {}, true},
       {"path",
        &ShapeSpec::path,
        "diameters",
        any_finite,
        "the path the rest shape is built along",
        {},
        true},
       {"smooth", &ShapeSpec::smooth, "", any_finite, "a smooth curve through the path's points"}}};
  return table;
}

template <>
const ParameterTable<JointSpec>& parameters<JointSpec>() {
  using J = JointSpec;
  static const ParameterTable<J> table{
      "joint",
      {{"type",
        &J::type,
        "",
        any_finite,
        "hinge, rotational or ball_and_socket",
        {"hinge", "rotational", "ball_and_socket"}},
       {"a", &J::a, "", any_finite, "the first object's name", {}, true},
       {"b", &J::b, "", any_finite, "the second object's name", {}, true},
       {"k_spring", &J::k_spring, "force/diameter", positive, "constant of every joint spring"},
       {"hinge_axis", &J::hinge_axis, "", any_finite,
        "hinge: its axis ([0, 0, 0]: across the connection)"}}};
  return table;
}

template <>
const ParameterTable<TrapSpec>& parameters<TrapSpec>() {
  using T = TrapSpec;
  static const ParameterTable<T> table{
      "trap",
      {{"object", &T::object, "", any_finite, "the object's name", {}, true},
       {"particle", &T::particle, "", non_negative, "index of the particle in the object"},
       {"offset", &T::offset, "diameters", coordinate, "target: the particle's position plus this"},
       {"stiffness", &T::stiffness, "force/diameter", non_negative, "of the trap spring"},
       {"release", &T::release, "cycle", non_negative, "removed at this cycle (0: never)"}}};
  return table;
}

template <>
const ParameterTable<TriggerSpec>& parameters<TriggerSpec>() {
  using T = TriggerSpec;
  static const ParameterTable<T> table{
      "trigger",
      {{"cycle", &T::cycle, "cycle", non_negative, "when", {}, true},
       {"object", &T::object, "", any_finite, "every object of this name...", {}, true},
       {"shape",
        &T::shape,
        "",
        any_finite,
        "...takes this shape ('initial': the built one)",
        {},
        true}}};
  return table;
}

template <>
const ParameterTable<HandsSetup>& parameters<HandsSetup>() {
  static const ParameterTable<HandsSetup> table{
      "hands",
      {{"frame_rate", &HandsSetup::frame_rate_hz, "Hz", Range{0, 1e4, true, false},
        "tracking samples and haptic frames per second"},
       {"cycles_per_frame", &HandsSetup::cycles_per_frame, "cycles", at_least_one,
        "simulation cycles between two frames"}}};
  return table;
}

}  // namespace tsg
