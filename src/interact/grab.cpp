#include "interact/grab.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace tsg {
namespace {

double pinch_distance(const HandSkeleton& s) {
  return norm(s[thumb_tip].position - s[index_tip].position);
}

double fist_distance(const HandSkeleton& s) {
  double sum = 0;
  for (HandJoint tip : {index_tip, middle_tip, ring_tip, little_tip})
    sum += norm(s[tip].position - s[palm].position);
  return sum / 4;
}

}  // namespace

template <>
const ParameterTable<GrabConfig>& parameters<GrabConfig>() {
  using G = GrabConfig;
  static const ParameterTable<G> table{
      "hands.grab",
      {{"pinch_close_m", &G::pinch_close_m, "m", positive,
        "thumb tip to index tip closer than this: a pinch"},
       {"pinch_open_m", &G::pinch_open_m, "m", positive,
        "a pinch lets go beyond this (>= pinch_close_m)"},
       {"fist_close_m", &G::fist_close_m, "m", positive,
        "mean of the four fingertips to the palm closer than this: a fist"},
       {"fist_open_m", &G::fist_open_m, "m", positive,
        "a fist lets go beyond this (>= fist_close_m)"},
       {"radius", &G::radius, "diameters", positive,
        "particles this close to the grab point are taken"},
       {"stiffness", &G::stiffness, "force/diameter", positive, "of each trap spring"}}};
  return table;
}

void validate(const GrabConfig& c) {
  check_ranges(c, "grab: ");
  if (!(c.pinch_open_m >= c.pinch_close_m))
    throw ParameterError("grab: pinch_open_m must be >= pinch_close_m, got " +
                         number(c.pinch_open_m));
  if (!(c.fist_open_m >= c.fist_close_m))
    throw ParameterError("grab: fist_open_m must be >= fist_close_m, got " + number(c.fist_open_m));
}

const char* to_string(Gesture g) {
  return g == Gesture::pinch ? "pinch" : g == Gesture::fist ? "fist" : "open";
}

Gesture classify(const HandSkeleton& s, const GrabConfig& c, Gesture previous) {
  const double pinch = pinch_distance(s), fist = fist_distance(s);
  if (previous == Gesture::fist && fist < c.fist_open_m) return Gesture::fist;
  if (previous == Gesture::pinch && pinch < c.pinch_open_m) return Gesture::pinch;
  if (fist < c.fist_close_m) return Gesture::fist;
  if (pinch < c.pinch_close_m) return Gesture::pinch;
  return Gesture::open;
}

Vec3d grab_point(const HandSkeleton& s, Gesture g) {
  return g == Gesture::fist ? s[palm].position
                            : (s[thumb_tip].position + s[index_tip].position) * 0.5;
}

void Grabber::update(Simulation& sim, const HandSkeleton& next, const HandConfig& hand,
                     const GrabConfig& grab, const std::vector<std::uint32_t>& exclude_objects) {
  const Gesture now = classify(next, grab, gesture_);
  if (now != gesture_ && gesture_ != Gesture::open) {  // opened (or changed grip): let go
    for (std::size_t t : traps_) sim.remove_trap(t);
    traps_.clear();
    held_.clear();
    offsets_.clear();
  }
  const Vec3d point = to_simulation(hand, grab_point(next, now));
  if (now != gesture_ && now != Gesture::open) {
    const Nodes& n = sim.system().nodes;
    const NodeState state = sim.state();
    for (std::uint32_t i = 0; i < n.size(); ++i) {
      if (n.kind[i] != NodeKind::particle || n.fixed[i]) continue;
      if (std::find(exclude_objects.begin(), exclude_objects.end(), n.object[i]) !=
          exclude_objects.end())
        continue;
      const Vec3d offset = state.position[i] - point;
      if (norm(offset) > grab.radius) continue;
      held_.push_back(i);
      offsets_.push_back(offset);
      traps_.push_back(sim.add_trap(i, point + offset, grab.stiffness));
    }
  } else {
    for (std::size_t k = 0; k < traps_.size(); ++k) sim.move_trap(traps_[k], point + offsets_[k]);
  }
  gesture_ = now;
}

}  // namespace tsg
