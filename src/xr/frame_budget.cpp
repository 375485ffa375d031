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

CycleBudget::CycleBudget(double period_s, double share, double floor)
    : period_s_(period_s), share_(share), floor_(floor) {
  set_period(period_s);
  if (!(share > 0 && share <= 1 && floor > 0 && floor <= share))
    throw ParameterError("the frame's shares must satisfy 0 < floor <= share <= 1");
}

void CycleBudget::set_period(double period_s) {
  if (!(std::isfinite(period_s) && period_s > 0))
    throw ParameterError("the display period must be finite and > 0");
  period_s_ = period_s;
}

void CycleBudget::batch_done(std::uint64_t cycles, double wall_s) {
  if (cycles == 0 || !(wall_s > 0)) return;
  last_cycles_ = cycles;
  last_wall_s_ = wall_s;
}

void CycleBudget::rendered(double wall_s) {
  if (wall_s >= 0) render_s_ = smoothed(render_s_, wall_s);
}

std::uint64_t CycleBudget::cycles() const {
  if (last_cycles_ == 0) return 1;
  const double free_s = std::max(share_ * period_s_ - render_s_, floor_ * period_s_);
  const double last = double(last_cycles_);
  const double n = std::clamp(std::floor(last * free_s / last_wall_s_), std::floor(last / 2),
                              2 * last + 1);
  return n < 1 ? 1 : n > 1e9 ? 1000000000 : std::uint64_t(n);
}

}  // namespace tsg
