// Procedural hands: a plausible adult hand (palm down, fingers along +x, back of the hand +y,
// the right thumb towards -z; the left hand mirrored) that can pinch and curl into a fist, and
// scripted gestures built from it — the source of the shipped recordings and of tests.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "interact/tracking.h"

namespace tsg {

// The hand with its wrist at `wrist` (metres), pinching by `pinch` and curled by `fist`
// (each 0..1).
HandSkeleton procedural_hand(Hand side, Vec3d wrist, double pinch = 0, double fist = 0);

// Gestures, in tracking space with the object to touch at the origin:
// push: the open hand comes down from 6 cm above until the index tip's lowest point is 1 cm
//   below the origin, holds, and goes back up (tracking lost for 0.2 s while holding);
// pinch: the point between the thumb and index tips comes down to the origin, the hand
//   pinches, lifts 5 cm, opens and goes back up;
// sweep: the index tip comes down to 2 mm below the origin and glides from z = -10 cm to +10 cm.
struct GestureScript {
  std::string name;
  double duration_s = 0;
  double lost_from_s = -1, lost_to_s = -1;  // tracking lost in between (none if from < 0)
};
const std::vector<std::string>& gesture_names();
// Throws ParameterError for an unknown name, listing the known ones.
GestureScript gesture_script(const std::string& name);

class ProceduralSource final : public TrackingSource {
 public:
  // One hand, or both (the left one mirrored and 12 cm further along +z).
  explicit ProceduralSource(GestureScript script, Hand side = Hand::right, bool both = false);
  TrackedHand sample(Hand hand, double time_s) override;
  bool present(Hand hand) const override { return both_ || hand == side_; }
  double duration_s() const override { return script_.duration_s; }

 private:
  GestureScript script_;
  Hand side_;
  bool both_;
  std::array<HandSkeleton, 2> last_{};
};

// A stand-in hand moved by a pointer (the viewer's mouse): the procedural hand with its index
// tip's touch point where the pointer is, pinching while the button is held.
class PointerSource final : public TrackingSource {
 public:
  explicit PointerSource(Hand side = Hand::right) : side_(side) {}
  // Where the pointer is (tracking space, metres) and whether its button is held.
  void set(Vec3d position_m, bool pressed) {
    position_ = position_m;
    pressed_ = pressed;
  }
  TrackedHand sample(Hand hand, double time_s) override;
  bool present(Hand hand) const override { return hand == side_; }
  double duration_s() const override { return 1e300; }  // as long as the user likes

 private:
  Hand side_;
  Vec3d position_{};
  bool pressed_ = false;
};

// A source by how users name it: a recording file, procedural:push|pinch|sweep, or mouse (a
// PointerSource); empty gives none (null). Throws ParameterError for a bad recording or name.
std::unique_ptr<TrackingSource> open_tracking_source(const std::string& spec);

// A recording of a source: one frame per hand every 1/rate_hz seconds.
std::vector<RecordedFrame> record(TrackingSource& source, double rate_hz);

}  // namespace tsg
