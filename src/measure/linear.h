// The spring network linearised at its rest shape: node i feels k_i P (u_j - u_i) from each
// spring to j (P the projector on the spring's direction, k_i the constant at i's end). It gives
// the static equilibrium under a load in one sparse solve, and the stiffest mode, which bounds
// the stable constants of the thesis's update.
#pragma once

#include <Eigen/Sparse>
#include <vector>

#include "core/system.h"

namespace tsg {

struct Stiffness {
  Eigen::SparseMatrix<double> K;        // 3 rows per free node; not symmetric (k_ap != k_pa)
  std::vector<std::ptrdiff_t> unknown;  // node -> index of its first row, -1 for fixed nodes
};

Stiffness stiffness_matrix(const System& system);

// Displacements of all nodes (fixed ones stay) under constant forces (per node). The anchor
// sets' free spin makes K singular; 1e-12 of the largest constant on the diagonal fixes those
// modes, which loads on the particles do not excite. Throws NumericalError if it fails.
std::vector<Vec3d> static_displacement(const System& system, const std::vector<Vec3d>& force);

// Largest eigenvalue of K (power iteration; the stiffest mode, real for these networks).
double stiffest_mode(const System& system);

// A mode of stiffness lambda is stable under v <- (1-d)(v + F), x <- x + v only if
// 0 < lambda < 2 (2 - d) / (1 - d) (docs/model.md).
inline double stability_limit(double drag) { return 2.0 * (2.0 - drag) / (1.0 - drag); }

}  // namespace tsg
