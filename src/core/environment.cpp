#include "core/environment.h"

#include <cmath>
#include <string>

#include "core/error.h"

namespace tsg {

namespace {
void require(bool ok, const char* name, double value, const char* rule) {
  if (!ok)
    throw ParameterError(std::string("environment: ") + name + " must be " + rule + ", got " +
                         number(value));
}
}  // namespace

void validate(const Environment& e) {
  require(std::isfinite(e.drag) && e.drag >= 0 && e.drag < 1, "drag", e.drag, "in [0, 1)");
  require(std::isfinite(e.gravity.x), "gravity.x", e.gravity.x, "finite");
  require(std::isfinite(e.gravity.y), "gravity.y", e.gravity.y, "finite");
  require(std::isfinite(e.gravity.z), "gravity.z", e.gravity.z, "finite");
  require(std::isfinite(e.collision_strength) && e.collision_strength >= 0,
          "collision_strength", e.collision_strength, "finite and >= 0");
  require(std::isfinite(e.contact_force_cap) && e.contact_force_cap > 0, "contact_force_cap",
          e.contact_force_cap, "finite and > 0");
  require(std::isfinite(e.temperature) && e.temperature >= 0, "temperature", e.temperature,
          "finite and >= 0");
  require(e.temperature == 0 || e.drag > 0, "drag", e.drag,
          "> 0 when temperature > 0 (Brownian forces balance the drag)");
}

}  // namespace tsg
