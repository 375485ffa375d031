#include "xr/frame_budget.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace tsg {
namespace {

constexpr double weight = 0.25;  // of the newest measurement

double smoothed(double average, double value) {
  return average > 0 ? average + weight * (value - average) : value;
}

}  // namespace

CycleBudget::CycleBudget(double period_s, double share) : period_s_(period_s), share_(share) {
  set_period(period_s);
  if (!(share > 0 && share <= 1)) throw ParameterError("the frame's share must be in (0, 1]");
}

void CycleBudget::set_period(double period_s) {
  if (!(std::isfinite(period_s) && period_s > 0))
    throw ParameterError("the display period must be finite and > 0");
  period_s_ = period_s;
}

void CycleBudget::batch_done(std::uint64_t cycles, double wall_s) {
  if (cycles == 0 || !(wall_s >= 0)) return;
  per_cycle_s_ = smoothed(per_cycle_s_, wall_s / double(cycles));
}

void CycleBudget::rendered(double wall_s) {
  if (wall_s >= 0) render_s_ = smoothed(render_s_, wall_s);
}

std::uint64_t CycleBudget::cycles() const {
  if (per_cycle_s_ <= 0) return 1;
  const double free_s = share_ * period_s_ - render_s_;
  const double n = std::floor(free_s / per_cycle_s_);
  return n < 1 ? 1 : n > 1e9 ? 1000000000 : std::uint64_t(n);
}

}  // namespace tsg
