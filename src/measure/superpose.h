// Root-mean-square deviation of two sets of points after the best rigid superposition (Kabsch):
// how far a molecule's shape is from another, whatever it has drifted or turned.
#pragma once

#include <vector>

#include "core/vec3.h"

namespace tsg {

double superposed_rmsd(const std::vector<Vec3d>& a, const std::vector<Vec3d>& b);

}  // namespace tsg
