#include "core/units.h"

#include <cmath>

#include "core/error.h"

namespace tsg {

Units microtubule_units() {
  return {"microtubule", 24e-9, 6.4761023597e-21, 4e-6 / 90.0, true, true};
}

Units molecule_units() { return {"molecule", 3.4e-10, 12 * 1.66053906660e-27, 1.0, false, true}; }

template <>
const ParameterTable<Units>& parameters<Units>() {
  static const ParameterTable<Units> table{
      "units",
      {{"diameter_m", &Units::diameter_m, "m", positive, "one length unit (a particle diameter)"},
       {"mass_kg", &Units::mass_kg, "kg", positive, "one particle mass"},
       {"cycle_s", &Units::cycle_s, "s", positive,
        "the physical time of one cycle (giving it makes times physical)"}}};
  return table;
}

void validate(const Units& u) { check_ranges(u, "units: "); }

}  // namespace tsg
