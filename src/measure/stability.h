// Stability of a filament under the thesis's update (its Table 12): each parameter set is run
// through a load and a release and classified, beside the limit predicted by the stiffest mode
// of the linearised network (measure/linear.h).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/backend.h"
#include "model/tensegrity.h"

namespace tsg {

enum class Stability { stable, vibrating, broken };
const char* to_string(Stability s);

struct StabilityCell {
  double k_aa = 0, k_ap = 0;
  double stiffest_mode = 0, limit = 0;  // predicted: stable when stiffest_mode < limit
  Stability observed = Stability::stable;
  double energy_ratio = 0;  // kinetic energy late / early after release (vibrating when > 0.5)
  bool predicted_stable() const { return stiffest_mode < limit; }
  // The prediction and the run disagree: predicted stable and broke, or predicted to break and
  // did not.
  bool disagrees() const { return predicted_stable() == (observed == Stability::broken); }
};

// The filament (first anchor set clamped) is pushed at its end for `cycles` cycles, then
// released for as long. Criteria, in order: broken when the state becomes non-finite or a node
// moves more than the filament's length; vibrating when the kinetic energy in the last quarter
// after release is more than half of that in the first quarter (no damping of an oscillation);
// otherwise stable. Drag 0.05.
inline constexpr std::uint64_t stability_cycles = 4000;
StabilityCell classify_stability(TensegrityParams p, std::unique_ptr<Backend> backend,
                                 std::uint64_t cycles = stability_cycles);

// The map of the thesis's Table 12: every k_aa (across) at every k_ap (down) on the other
// parameters of `p`, each cell on a fresh backend.
struct StabilityMap {
  std::vector<double> k_aa, k_ap;
  std::vector<StabilityCell> cells;  // row by row: cells[row * k_aa.size() + column]
  int disagreements = 0;             // cells where StabilityCell::disagrees
};
StabilityMap stability_map(const TensegrityParams& p, const std::vector<double>& k_aa,
                           const std::vector<double>& k_ap, const BackendFactory& backend,
                           std::uint64_t cycles = stability_cycles);

}  // namespace tsg
