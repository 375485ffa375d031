// Simulation units (length = particle diameter, mass = particle mass, time = one cycle) and their
// conversion to SI. The thesis's microtubule units are a named preset.
#pragma once

#include <string>

#include "core/parameters.h"

namespace tsg {

struct Units {
  std::string name = "simulation";
  double diameter_m = 1;   // one length unit in metres
  double mass_kg = 1;      // one particle mass in kilograms
  double cycle_s = 1;      // real time of one compute cycle in seconds
  bool real_time = false;  // whether cycle_s is a physical time scale (reports give seconds)
  // Whether diameter_m is a physical length scale (a preset's or the scene's own); without one,
  // files for other tools give one length unit as one Angstrom and say so.
  bool real_length = false;

  double length_m(double diameters) const { return diameters * diameter_m; }
  double time_s(double cycles) const { return cycles * cycle_s; }
  double force_n(double f) const { return f * mass_kg * diameter_m / (cycle_s * cycle_s); }
  double energy_j(double e) const {
    return e * mass_kg * diameter_m * diameter_m / (cycle_s * cycle_s);
  }
  // Flexural rigidity, thesis Eq. 26: EI = EI_sim m d^3 / t_cycle^2.
  double flexural_rigidity_si(double ei_sim) const {
    return ei_sim * mass_kg * diameter_m * diameter_m * diameter_m / (cycle_s * cycle_s);
  }
};

// d = 24 nm, m = 6.4761023597e-21 kg (78 tubulin monomers), 90 cycles per second of simulation
// with 1 s of simulation = 4 us real: one cycle = 4e-6 / 90 s = 44.44 ns (thesis section 4.6).
Units microtubule_units();

// Molecules (docs/molecules.md): one length unit = 3.4 Angstrom (the van der Waals diameter of
// carbon), one mass unit = 12 Da (a carbon atom). No physical time scale is claimed for a cycle:
// cycle_s = 1, and times are reported in cycles.
Units molecule_units();

// The scales a scene's [units] may set (its `preset` picks the starting point).
template <>
const ParameterTable<Units>& parameters<Units>();

// Throws ParameterError unless every scale is finite and > 0.
void validate(const Units& units);

}  // namespace tsg
