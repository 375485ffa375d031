#include "session/clock.h"

#include <cmath>

#include "core/error.h"

namespace tsg {

double SteadyClock::now_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void ManualClock::set(double t_s) {
  if (!std::isfinite(t_s) || t_s < now_s_)
    throw ParameterError("clock: time " + number(t_s) + " s is not finite or goes back from " +
                         number(now_s_) + " s");
  now_s_ = t_s;
}

FrameClock::FrameClock(double rate_hz) : rate_hz_(rate_hz) {
  require_positive("clock: frame rate", rate_hz);
}

}  // namespace tsg
