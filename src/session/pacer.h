// How many cycles each frame runs so that the simulation keeps pace with a clock: it runs
// cycles_per_frame cycles per frame period of the clock's time, whatever the frames' real
// spacing. A late frame (the clock jumped by n periods) runs the n periods' cycles; past
// max_frames periods the rest of the time is dropped, so a slow machine never accumulates a
// burst that grows without bound.
#pragma once

#include <cstdint>

#include "session/clock.h"

namespace tsg {

struct Tick {
  double time_s = 0;         // the clock's time this frame shows
  std::uint64_t cycles = 0;  // to run now
  double dropped_s = 0;      // clock time left behind (more than max_frames periods late)
};

class Pacer {
 public:
  // Throws ParameterError for a period that is not finite and > 0 or max_frames 0.
  Pacer(const Clock& clock, double frame_period_s, std::uint64_t cycles_per_frame,
        std::uint64_t max_frames = 4);

  // The cycles due since the last tick (from the clock's time now), at most `most`: a caller
  // that would rather keep its frame rate than the pace (the interactive window on a machine
  // too slow for it) gives what the machine runs in one frame period, and the rest is dropped.
  Tick tick(std::uint64_t most = UINT64_MAX);
  // Nothing is owed from now on (after a pause, a reset).
  void restart();
  // From the last tick on at the new rate (the viewer's panel changes it).
  void set_cycles_per_frame(std::uint64_t cycles);
  std::uint64_t cycles_per_frame() const { return cycles_per_frame_; }
  double frame_period_s() const { return period_s_; }

 private:
  const Clock& clock_;
  double period_s_;
  std::uint64_t cycles_per_frame_, max_frames_;
  double origin_s_ = 0;      // the schedule's start on the clock
  double last_s_ = 0;        // the last tick's time
  std::uint64_t given_ = 0;  // cycles handed out since origin_s_
};

}  // namespace tsg
