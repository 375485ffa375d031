// Creep and recovery (thesis section 4.6, SPEC section 4): the cantilever load applied, held
// until the end deflection has settled, then released; both branches fitted by a Kelvin-Voigt
// solid, y = y_inf (1 - exp(-t / tau)) and y = y_1 exp(-(t - t_1) / tau).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "measure/bend.h"

namespace tsg {

struct ExponentialFit {
  double amplitude = 0, tau = 0, r2 = 0;  // tau in cycles
};

// Least squares over tau (golden section on log tau), the amplitude solved exactly for each
// tau. rising: y = A (1 - exp(-t/tau)); otherwise y = A exp(-t/tau). t from 0.
ExponentialFit fit_exponential(const std::vector<double>& t, const std::vector<double>& y,
                               bool rising);

struct CreepResult {
  std::vector<double> cycle, deflection;  // the end deflection against time, every sample
  std::uint64_t release_cycle = 0;
  ExponentialFit load, recovery;
  // Cycles from load (release) until the deflection is within 1 % of its settled value: the
  // thesis's retardation (relaxation) time, measured on the data, not the fit.
  std::uint64_t retardation_cycles = 0, relaxation_cycles = 0;
  double permanent_deformation = 0;  // deflection left after recovery / deflection at release
  bool converged = false;            // both branches settled before max_cycles
};

// The two Kelvin-Voigt fits at each sample's cycle: the load's up to the release, the
// recovery's after it.
std::vector<double> fitted_deflection(const CreepResult& r);

// Holds the load until the creep left is below 0.1 % (as bend_dynamic), then releases and runs
// as long again (at least until the same criterion holds for the recovery).
CreepResult creep(const Cantilever& c, std::unique_ptr<Backend> backend,
                  std::uint64_t sample_every = 100, std::uint64_t max_cycles = 4000000);

}  // namespace tsg
