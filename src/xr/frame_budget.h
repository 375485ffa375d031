// The cycles a VR frame may give the simulation so that simulating plus rendering fit the
// display period (11.1 ms at 90 Hz), with a share of the period kept free for the runtime and
// the compositor: the last batch's cycles scaled by the time free for simulating (the period's
// share less the smoothed rendering time) over the batch's wall time, at most doubled or halved
// from one batch to the next. A batch's cost is not proportional to its cycles (starting it,
// the hands' moves and the threads' wake-up cost the same for 1 cycle as for 100), so the
// scaling converges on what fits rather than dividing by a cost per cycle. Where rendering
// alone takes more than the share, the frame rate is lost anyway: the simulation still gets a
// quarter of the period rather than stopping (measured on 2 cores: the 128-filament swarm's two
// eyes take 15 ms in llvmpipe). The frame never waits for the simulation; this keeps the
// batches short enough that a fresh snapshot is ready every frame or two.
#pragma once

#include <cstdint>

namespace tsg {

class CycleBudget {
 public:
  // `share`: the part of the period that rendering and simulating may take together; `floor`:
  // the part the simulation gets however long rendering takes.
  explicit CycleBudget(double period_s, double share = 0.8, double floor = 0.25);
  void set_period(double period_s);  // the runtime's display period changed

  void batch_done(std::uint64_t cycles, double wall_s);  // a finished batch's measured cost
  void rendered(double wall_s);                          // a frame's rendering time
  // At least 1; 1 until a batch has been measured.
  std::uint64_t cycles() const;
  double render_s() const { return render_s_; }

 private:
  double period_s_, share_, floor_;
  std::uint64_t last_cycles_ = 0;  // the last batch: its cycles and wall time
  double last_wall_s_ = 0;
  double render_s_ = 0;  // an exponential moving average (weight 1/4)
};

}  // namespace tsg
