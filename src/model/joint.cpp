#include "model/joint.h"

#include <array>
#include <cmath>

#include "core/error.h"

namespace tsg {
namespace {

Vec3d centre(const System& s, const std::array<std::uint32_t, 4>& set) {
  Vec3d c{};
  for (std::uint32_t n : set) c += s.nodes.position[n];
  return c * 0.25;
}

}  // namespace

std::vector<std::uint32_t> add_joint(System& system, const ObjectNodes& a, const ObjectNodes& b,
                                     const JointParams& p, std::uint32_t object_id) {
  if (a.anchor_sets.empty() || b.anchor_sets.empty())
    throw ParameterError("joint: both objects must be tensegrity filaments (with anchor sets)");
  require_positive("joint: k", p.k);
  // The facing ends: the pair of end sets whose centres are nearest.
  const std::array<std::uint32_t, 4>* ends_a[2] = {&a.anchor_sets.front(), &a.anchor_sets.back()};
  const std::array<std::uint32_t, 4>* ends_b[2] = {&b.anchor_sets.front(), &b.anchor_sets.back()};
  const std::array<std::uint32_t, 4>*set_a = nullptr, *set_b = nullptr;
  double best = HUGE_VAL;
  for (auto* ea : ends_a)
    for (auto* eb : ends_b) {
      const double d = norm(centre(system, *eb) - centre(system, *ea));
      if (d < best) best = d, set_a = ea, set_b = eb;
    }
  const Vec3d ca = centre(system, *set_a), cb = centre(system, *set_b);
  if (best < 0.5)
    throw ParameterError("joint: the facing end anchor sets are " + number(best) +
                         " diameters apart; place the objects at least 0.5 apart");
  const Vec3d mid = (ca + cb) * 0.5, along = normalized(cb - ca);
  // Joint anchors never lie in the plane of either set, so that each is held to first order by
  // both squares; `half` is the sets' anchor distance.
  const double half = norm(system.nodes.position[(*set_b)[0]] - cb);
  std::vector<Vec3d> at;
  switch (p.kind) {
    case JointKind::ball_and_socket: at = {mid}; break;
    case JointKind::rotational:  // on the axis, `half` behind each set: a long lever
      at = {ca - along * half, cb + along * half};
      break;
    case JointKind::hinge: {
      Vec3d axis = p.hinge_axis ? *p.hinge_axis : system.nodes.position[(*set_b)[0]] - cb;
      axis = normalized(axis - along * dot(axis, along));
      if (!(norm(axis) > 0.5))
        throw ParameterError("joint: the hinge axis must not be parallel to the connection");
      at = {mid - axis * half, mid + axis * half};
      break;
    }
  }
  std::vector<std::uint32_t> joints;
  for (const Vec3d& x : at) {
    const std::uint32_t j = system.nodes.add(NodeKind::anchor, x, 0.0, object_id);
    joints.push_back(j);
    for (const auto* set : {set_a, set_b})
      for (std::uint32_t n : *set) system.add_spring(j, n, p.k, SpringRole::joint);
  }
  return joints;
}

}  // namespace tsg
