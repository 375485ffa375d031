// Tracking sources behind one interface: where the hands' skeletons come from each frame. A
// recorded file replayed (format in docs/haptics.md), or a procedural gesture; OpenXR hand
// tracking and the viewer's mouse plug in the same way. Tracking lost: the hand freezes at its
// last pose and the source says so.
#pragma once

#include <string>
#include <vector>

#include "interact/hand_skeleton.h"

namespace tsg {

enum class Hand { left, right };
const char* to_string(Hand hand);  // "left", "right"

struct TrackedHand {
  HandSkeleton skeleton{};
  bool tracked = false;  // false: tracking lost, skeleton is the last pose seen (frozen)
  // The hand is put there at once instead of moving there through the frame's cycles (it
  // appears, or goes back to where it waits): it sweeps through nothing on the way.
  bool placed = false;
};

class TrackingSource {
 public:
  virtual ~TrackingSource() = default;
  virtual TrackedHand sample(Hand hand, double time_s) = 0;
  // Whether the source ever tracks this hand, and how long it runs (seconds).
  virtual bool present(Hand hand) const = 0;
  virtual double duration_s() const = 0;
};

struct RecordedFrame {
  double time_s = 0;
  Hand hand = Hand::right;
  bool tracked = true;
  HandSkeleton skeleton{};
};

// Reads a recording; throws ParameterError naming file and line for anything malformed.
std::vector<RecordedFrame> read_recording(const std::string& file);
// Writes one atomically.
void write_recording(const std::string& file, const std::vector<RecordedFrame>& frames);

// Replays frames: positions interpolated linearly between the two frames around the time
// (orientation and radius from the earlier one); lost frames freeze the hand. Before a hand's
// first frame it sits, untracked, on that frame's pose.
class ReplaySource final : public TrackingSource {
 public:
  explicit ReplaySource(std::vector<RecordedFrame> frames);
  TrackedHand sample(Hand hand, double time_s) override;
  bool present(Hand hand) const override;
  double duration_s() const override;

 private:
  std::vector<RecordedFrame> frames_;
};

}  // namespace tsg
