// The static cantilever bend (thesis section 4.5, SPEC section 4): the first anchor set clamped,
// a constant push r on the n end particles; the end deflection y(L) gives the flexural rigidity
// EI_sim = n r L^3 / (3 y(L)) (Eq. 25), in SI by the units (Eq. 26), and the particles'
// deflections are compared with the cantilever curve (Eq. 28).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/backend.h"
#include "core/system.h"
#include "core/units.h"
#include "model/object.h"
#include "model/tensegrity.h"

namespace tsg {

// Eq. 25: the flexural rigidity of a cantilever of length L whose end deflects by y(L) under
// the force F on its end: F L^3 / (3 y(L)).
double cantilever_ei(double force, double length, double deflection_end);
// Eq. 28: its deflection at x (0 at the clamp): F L^3 / (6 EI) (3 s^2 - s^3), s = x / L.
double cantilever_deflection(double force, double length, double ei, double x);

struct Cantilever {
  System system;  // the filament along +x from the origin, first anchor set fixed
  ObjectNodes object;
  std::uint32_t pushed = 0;  // end particles pushed
  double push = 0;           // force on each, along +y
  double length = 0;         // first to last particle, diameters
};

// `pushed` = 0 pushes the last section. Throws ParameterError for bad parameters or a push
// that is not finite and > 0.
Cantilever make_cantilever(const TensegrityParams& p, std::uint32_t pushed, double push);

// The cantilever pushed so that the end deflects by `ratio` of L (from a static solve): inside
// the small-deflection regime of Eq. 25 and 28 at the default 1 %.
Cantilever make_small_deflection_cantilever(const TensegrityParams& p, std::uint32_t pushed = 0,
                                            double ratio = 0.01);

struct BendResult {
  std::string method;         // "dynamic" or "static"
  double deflection_end = 0;  // y(L), diameters
  double ei_sim = 0;
  double profile_max_error = 0;  // max |y_i - Eq. 28| / y(L) over the particles
  bool converged = false;
  std::uint64_t cycles = 0;    // dynamic: cycles run
  double remaining_creep = 0;  // dynamic: estimated creep still to come, as a fraction of y(L)
  std::vector<double> x, y;    // the profile: particle position along the axis, deflection
};

// Runs the thesis's update on `backend` until the end deflection has converged: the creep still
// to come, estimated from the geometric shrinking of its change over successive windows of
// `window` cycles, is below `tolerance` of y(L); or until `max_cycles` have run (converged =
// false).
BendResult bend_dynamic(const Cantilever& c, std::unique_ptr<Backend> backend,
                        std::uint64_t max_cycles = 4000000, std::uint64_t window = 2000,
                        double tolerance = 1e-3);

// The same equilibrium from one sparse linear solve of the spring network linearised at its
// rest shape (measure/linear.h).
BendResult bend_static(const Cantilever& c);

}  // namespace tsg
