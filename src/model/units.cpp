#include "model/units.h"

#include <cmath>

#include "core/error.h"

namespace tsg {

Units microtubule_units() {
  return {"microtubule", 24e-9, 6.4761023597e-21, 4e-6 / 90.0, true};
}

Units molecule_units() { return {"molecule", 3.4e-10, 12 * 1.66053906660e-27, 1.0, false}; }

void validate(const Units& u) {
  auto check = [](const char* name, double v) { require_positive(std::string("units: ") + name, v); };
  check("diameter_m", u.diameter_m);
  check("mass_kg", u.mass_kg);
  check("cycle_s", u.cycle_s);
}

}  // namespace tsg
