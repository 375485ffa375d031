#include "core/environment.h"

#include "core/error.h"

namespace tsg {

template <>
const ParameterTable<Environment>& parameters<Environment>() {
  using E = Environment;
  static const ParameterTable<E> table{
      "environment",
      {{"dynamics",
        &E::dynamics,
        "",
        any_finite,
        "thesis: the thesis's update in simulation units; overdamped: Brownian dynamics in "
        "physical time (viscosity, temperature_kelvin, time_step)",
        {"thesis", "overdamped"}},
       {"drag", &E::drag, "per cycle", from_to(0, 1).open_above(),
        "k_drag: the fraction of its velocity a node loses each cycle"},
       {"gravity", &E::gravity, "diameters/cycle^2", any_finite,
        "velocity added to every free node each cycle"},
       {"collision_strength", &E::collision_strength, "force/diameter", non_negative,
        "contact stiffness at first touch"},
       {"contact_force_cap", &E::contact_force_cap, "force", positive,
        "largest force of one contact, so that overlaps cannot launch particles"},
       {"temperature", &E::temperature, "kT (simulation energy)", non_negative,
        "Brownian forces when > 0"},
       {"seed", &E::seed, "", non_negative, "key of the Brownian forces"},
       {"exclude_bonded_contacts", &E::exclude_bonded_contacts, "", any_finite,
        "no contact force between two nodes joined by a spring (chain neighbours touch by "
        "construction)"},
       {"viscosity", &E::viscosity, "Pa s", positive,
        "overdamped: viscosity of the liquid (water 1e-3, cytoplasm about 0.1)"},
       {"temperature_kelvin", &E::temperature_kelvin, "K", non_negative,
        "overdamped: temperature of the liquid (Brownian motion when > 0)"},
       {"time_step", &E::time_step, "s", positive, "overdamped: physical time of one cycle"},
       {"implicitness", &E::implicitness, "", from_to(0.5, 1),
        "overdamped: theta of the particles' semi-implicit step (0.5 keeps the thermal "
        "fluctuations of every mode at any time step, 1 damps the fast ones: docs/model.md)"},
       {"newton_iterations", &E::newton_iterations, "", from_to(0, 10),
        "overdamped: Newton's iterations on the nonlinear step after the linearised one, each "
        "a new linearisation and factorisation (1 lets a free filament's bending take a three "
        "times longer step: docs/model.md)"}}};
  return table;
}

void validate(const Environment& e) {
  check_ranges(e, "environment: ");
  if (e.overdamped() && e.temperature > 0)
    throw ParameterError(
        "environment: temperature is kT of the thesis's dynamics; the overdamped dynamics "
        "takes temperature_kelvin, got temperature = " +
        number(e.temperature));
  if (!e.overdamped() && e.temperature_kelvin > 0)
    throw ParameterError(
        "environment: temperature_kelvin is read by the overdamped dynamics (dynamics = "
        "\"overdamped\"); the thesis's takes temperature (kT in simulation units), got "
        "temperature_kelvin = " +
        number(e.temperature_kelvin));
  if (!e.overdamped() && e.temperature > 0 && !(e.drag > 0))
    throw ParameterError(
        "environment: drag must be > 0 when temperature > 0 (Brownian forces "
        "balance the drag), got " +
        number(e.drag));
}

}  // namespace tsg
