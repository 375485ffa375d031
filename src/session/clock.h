// Where a run takes its time from. The front-end injects one: the viewer's frame clock (wall
// time), VR's predicted display times or a network tick (set from outside), or a clock that
// steps by whole frames (offline replay, headless pictures, tests). Times are seconds and never
// go back.
#pragma once

#include <chrono>
#include <cstdint>

namespace tsg {

class Clock {
 public:
  virtual ~Clock() = default;
  virtual double now_s() const = 0;
};

// Wall time since the clock was made (std::chrono::steady_clock).
class SteadyClock final : public Clock {
 public:
  double now_s() const override;

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// Time set by its owner: a VR runtime's predicted display time, a server's tick, a test.
// Throws ParameterError for a time that is not finite or goes back.
class ManualClock final : public Clock {
 public:
  double now_s() const override { return now_s_; }
  void set(double t_s);

 private:
  double now_s_ = 0;
};

// Whole frames at a rate: frame k is at k / rate exactly (no sum of rounded periods), so that
// a replay or a headless run gives the same frames every time. next(n) moves on n frames (n > 1:
// frames dropped).
class FrameClock final : public Clock {
 public:
  explicit FrameClock(double rate_hz);  // throws ParameterError unless finite and > 0
  double now_s() const override { return double(frame_) / rate_hz_; }
  void next(std::uint64_t frames = 1) { frame_ += frames; }
  std::uint64_t frame() const { return frame_; }
  double rate_hz() const { return rate_hz_; }

 private:
  double rate_hz_;
  std::uint64_t frame_ = 0;
};

}  // namespace tsg
