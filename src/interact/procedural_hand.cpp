#include "interact/procedural_hand.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace tsg {
namespace {

struct JointShape {
  Vec3d open, pinched, curled;  // right hand, wrist at the origin, metres
  double radius;
};

// Open positions: a hand about 19 cm long and 8 cm wide. Pinched: thumb and index tips 12 mm
// apart below the index finger; curled: fingertips 4 cm from the palm.
constexpr JointShape shapes[hand_joint_count] = {
    {{0.05, 0, 0}, {0.05, 0, 0}, {0.05, 0, 0}, 0.02},  // palm
    {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, 0.02},           // wrist
    {{0.02, -0.01, -0.02}, {0.02, -0.01, -0.02}, {0.02, -0.01, -0.02}, 0.011},
    {{0.045, -0.015, -0.045}, {0.045, -0.015, -0.045}, {0.045, -0.015, -0.045}, 0.01},
    {{0.075, -0.015, -0.06}, {0.1, -0.03, -0.055}, {0.075, -0.015, -0.06}, 0.009},
    {{0.1, -0.015, -0.068}, {0.13, -0.04, -0.051}, {0.1, -0.015, -0.068}, 0.008},
    {{0.015, 0, -0.018}, {0.015, 0, -0.018}, {0.015, 0, -0.018}, 0.01},  // index
    {{0.09, 0, -0.025}, {0.09, 0, -0.025}, {0.09, 0, -0.025}, 0.009},
    {{0.13, 0, -0.028}, {0.125, -0.02, -0.03}, {0.11, -0.025, -0.025}, 0.008},
    {{0.155, 0, -0.03}, {0.135, -0.035, -0.036}, {0.09, -0.04, -0.025}, 0.0075},
    {{0.175, 0, -0.031}, {0.13, -0.04, -0.039}, {0.07, -0.03, -0.025}, 0.007},
    {{0.015, 0, -0.005}, {0.015, 0, -0.005}, {0.015, 0, -0.005}, 0.01},  // middle
    {{0.095, 0, -0.007}, {0.095, 0, -0.007}, {0.095, 0, -0.007}, 0.009},
    {{0.14, 0, -0.008}, {0.14, 0, -0.008}, {0.115, -0.025, -0.007}, 0.008},
    {{0.168, 0, -0.008}, {0.168, 0, -0.008}, {0.095, -0.04, -0.007}, 0.0075},
    {{0.19, 0, -0.008}, {0.19, 0, -0.008}, {0.072, -0.03, -0.007}, 0.007},
    {{0.015, 0, 0.008}, {0.015, 0, 0.008}, {0.015, 0, 0.008}, 0.01},  // ring
    {{0.09, 0, 0.01}, {0.09, 0, 0.01}, {0.09, 0, 0.01}, 0.009},
    {{0.132, 0, 0.012}, {0.132, 0, 0.012}, {0.11, -0.025, 0.01}, 0.008},
    {{0.158, 0, 0.013}, {0.158, 0, 0.013}, {0.09, -0.04, 0.01}, 0.0075},
    {{0.178, 0, 0.014}, {0.178, 0, 0.014}, {0.07, -0.03, 0.01}, 0.007},
    {{0.015, 0, 0.02}, {0.015, 0, 0.02}, {0.015, 0, 0.02}, 0.01},  // little
    {{0.08, 0, 0.026}, {0.08, 0, 0.026}, {0.08, 0, 0.026}, 0.009},
    {{0.113, 0, 0.03}, {0.113, 0, 0.03}, {0.1, -0.022, 0.026}, 0.008},
    {{0.133, 0, 0.032}, {0.133, 0, 0.032}, {0.085, -0.035, 0.026}, 0.0075},
    {{0.15, 0, 0.034}, {0.15, 0, 0.034}, {0.068, -0.027, 0.026}, 0.007},
};

// Fingers along +x (-Z of each joint), back of the hand +y: a quarter turn about y.
constexpr std::array<double, 4> palm_down{0, -0.70710678118654752, 0, 0.70710678118654752};

// The open index tip's lowest point and the point between the pinched tips: where the
// gestures' heights are measured from.
constexpr Vec3d index_touch{0.175, -0.007, -0.031};
constexpr Vec3d pinch_point{0.13, -0.04, -0.045};

double smooth(double t0, double t1, double t) {
  const double u = std::clamp((t - t0) / (t1 - t0), 0.0, 1.0);
  return u * u * (3 - 2 * u);
}

}  // namespace

HandSkeleton procedural_hand(Hand side, Vec3d wrist, double pinch, double fist) {
  HandSkeleton s{};
  for (std::size_t j = 0; j < hand_joint_count; ++j) {
    const JointShape& js = shapes[j];
    Vec3d p = js.open + (js.pinched - js.open) * pinch + (js.curled - js.open) * fist;
    if (side == Hand::left) p.z = -p.z;
    s[j].position = wrist + p;
    s[j].orientation = palm_down;
    s[j].radius = js.radius;
  }
  return s;
}

const std::vector<std::string>& gesture_names() {
  static const std::vector<std::string> names{"push", "pinch", "sweep"};
  return names;
}

GestureScript gesture_script(const std::string& name) {
  if (name == "push") return {"push", 4.0, 2.2, 2.4};  // lost for 0.2 s while pressing
  if (name == "pinch") return {"pinch", 5.0};
  if (name == "sweep") return {"sweep", 4.0};
  std::string known;
  for (const std::string& n : gesture_names()) known += " " + n;
  throw ParameterError("unknown gesture '" + name + "'; known:" + known);
}

ProceduralSource::ProceduralSource(GestureScript script, Hand side, bool both)
    : script_(std::move(script)), side_(side), both_(both) {
  for (Hand h : {Hand::left, Hand::right})
    if (present(h)) last_[std::size_t(h)] = sample(h, 0).skeleton;
}

TrackedHand ProceduralSource::sample(Hand hand, double t) {
  TrackedHand out;
  if (!present(hand)) return out;
  const bool lost = script_.lost_from_s >= 0 && t >= script_.lost_from_s && t < script_.lost_to_s;
  if (lost) {
    out.skeleton = last_[std::size_t(hand)];
    return out;
  }
  Vec3d at{};  // where the gesture's reference point goes
  Vec3d reference = index_touch;
  double pinch = 0;
  if (script_.name == "push") {  // down 6 cm, 1 cm into what is there, hold, back up
    at.y = 0.06 - 0.07 * smooth(0.3, 1.8, t) + 0.07 * smooth(2.6, 3.8, t);
  } else if (script_.name == "pinch") {  // the pinch point down onto the object, lift, let go
    reference = pinch_point;
    at.y = 0.05 - 0.05 * smooth(0.2, 1.4, t) + 0.05 * smooth(2.0, 3.2, t) +
           0.03 * smooth(4.2, 4.9, t);
    pinch = smooth(1.4, 1.9, t) * (1 - smooth(3.4, 3.9, t));
  } else {  // sweep: down to 2 mm into the surface, then along z
    at.y = 0.04 - 0.042 * smooth(0.0, 0.8, t);
    at.z = -0.1 + 0.2 * smooth(0.8, 3.6, t);
  }
  if (hand == Hand::left) reference.z = -reference.z;
  Vec3d wrist = at - reference;
  if (both_ && hand == Hand::left) wrist.z += 0.12;
  out.skeleton = procedural_hand(hand, wrist, pinch, 0);
  out.tracked = true;
  last_[std::size_t(hand)] = out.skeleton;
  return out;
}

TrackedHand PointerSource::sample(Hand hand, double) {
  TrackedHand out;
  if (hand != side_) return out;
  Vec3d reference = pressed_ ? pinch_point : index_touch;
  if (hand == Hand::left) reference.z = -reference.z;
  out.skeleton = procedural_hand(hand, position_ - reference, pressed_ ? 1.0 : 0.0);
  out.tracked = true;
  return out;
}

std::unique_ptr<TrackingSource> open_tracking_source(const std::string& spec) {
  if (spec.empty()) return nullptr;
  if (spec == "mouse") return std::make_unique<PointerSource>();
  const std::string procedural = "procedural:";
  if (spec.rfind(procedural, 0) == 0)
    return std::make_unique<ProceduralSource>(gesture_script(spec.substr(procedural.size())));
  return std::make_unique<ReplaySource>(read_recording(spec));
}

std::vector<RecordedFrame> record(TrackingSource& source, double rate_hz) {
  require_positive("recording rate", rate_hz);
  std::vector<RecordedFrame> frames;
  const auto steps = std::size_t(std::ceil(source.duration_s() * rate_hz));
  for (std::size_t k = 0; k <= steps; ++k) {
    const double t = double(k) / rate_hz;
    for (Hand h : {Hand::left, Hand::right}) {
      if (!source.present(h)) continue;
      const TrackedHand s = source.sample(h, t);
      frames.push_back({t, h, s.tracked, s.skeleton});
    }
  }
  return frames;
}

}  // namespace tsg
