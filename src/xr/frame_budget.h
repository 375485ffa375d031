// The cycles a VR frame may give the simulation so that simulating plus rendering fit the
// display period (11.1 ms at 90 Hz): from the measured seconds per cycle of the last batches and
// the measured rendering time, both smoothed, with a share of the period kept free for the
// runtime and the compositor. The frame never waits for the simulation; this keeps the batches
// short enough that a fresh snapshot is ready every frame or two.
#pragma once

#include <cstdint>

namespace tsg {

class CycleBudget {
 public:
  // `share`: the part of the period that rendering and simulating may take together.
  explicit CycleBudget(double period_s, double share = 0.8);
  void set_period(double period_s);  // the runtime's display period changed

  void batch_done(std::uint64_t cycles, double wall_s);  // a finished batch's measured cost
  void rendered(double wall_s);                          // a frame's rendering time
  // At least 1; 1 until a batch has been measured.
  std::uint64_t cycles() const;
  double seconds_per_cycle() const { return per_cycle_s_; }
  double render_s() const { return render_s_; }

 private:
  double period_s_, share_;
  double per_cycle_s_ = 0, render_s_ = 0;  // exponential moving averages (weight 1/4)
};

}  // namespace tsg
