#include "session/pacer.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace tsg {

Pacer::Pacer(const Clock& clock, double frame_period_s, std::uint64_t cycles_per_frame,
             std::uint64_t max_frames)
    : clock_(clock),
      period_s_(frame_period_s),
      cycles_per_frame_(cycles_per_frame),
      max_frames_(max_frames) {
  require_positive("pacer: frame period (s)", frame_period_s);
  if (max_frames == 0) throw ParameterError("pacer: max_frames must be >= 1");
  restart();
}

void Pacer::restart() {
  origin_s_ = last_s_ = clock_.now_s();
  given_ = 0;
}

void Pacer::set_cycles_per_frame(std::uint64_t cycles) {
  if (cycles == cycles_per_frame_) return;
  cycles_per_frame_ = cycles;
  origin_s_ = last_s_;
  given_ = 0;
}

Tick Pacer::tick(std::uint64_t most) {
  Tick t;
  t.time_s = clock_.now_s();
  last_s_ = t.time_s;
  // Cycles due since the origin, counted from it (not summed per frame, so that whole periods
  // give whole frames' cycles exactly); the 1e-6 absorbs the rounding of the division.
  const double frames = std::max(0.0, (t.time_s - origin_s_) / period_s_);
  const auto due = std::uint64_t(std::floor(frames * double(cycles_per_frame_) + 1e-6));
  const std::uint64_t owed = due > given_ ? due - given_ : 0;
  most = std::min(most, max_frames_ * cycles_per_frame_);
  if (owed <= most) {
    t.cycles = owed;
    given_ += owed;
    return t;
  }
  t.cycles = most;
  t.dropped_s = double(owed - most) / double(cycles_per_frame_) * period_s_;
  origin_s_ = t.time_s;
  given_ = 0;
  return t;
}

}  // namespace tsg
