#include "core/environment.h"

#include "core/error.h"

namespace tsg {

template <>
const ParameterTable<Environment>& parameters<Environment>() {
  using E = Environment;
  static const ParameterTable<E> table{
      "environment",
      {{"drag", &E::drag, "per cycle", from_to(0, 1).open_above(),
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
        "construction)"}}};
  return table;
}

void validate(const Environment& e) {
  check_ranges(e, "environment: ");
  if (e.temperature > 0 && !(e.drag > 0))
    throw ParameterError(
        "environment: drag must be > 0 when temperature > 0 (Brownian forces "
        "balance the drag), got " +
        number(e.drag));
}

}  // namespace tsg
