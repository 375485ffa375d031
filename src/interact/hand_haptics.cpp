#include "interact/hand_haptics.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace tsg {

HandHaptics::HandHaptics(const Simulation& sim, const ParticleHand& hand,
                         std::array<std::uint8_t, haptic_site_count> parts, HapticMapping mapping) {
  const std::vector<std::uint32_t>& fixed = sim.fixed_nodes();
  for (std::uint32_t node : hand.nodes) {
    const auto it = std::lower_bound(fixed.begin(), fixed.end(), node);
    if (it == fixed.end() || *it != node)
      throw ParameterError("hand particle " + std::to_string(node) + " is not a fixed node");
    slot_.push_back(std::size_t(it - fixed.begin()));
  }
  for (std::size_t s = 0; s < haptic_site_count; ++s) renderers_.emplace_back(parts[s], mapping);
  for (double r : sim.system().nodes.radius) max_radius_ = std::max(max_radius_, r);
}

std::array<HapticSiteFrame, haptic_site_count> HandHaptics::frame(
    const Simulation& sim, const ParticleHand& hand, const std::vector<Vec3d>& reactions,
    const std::function<const NodeState&()>& state, const std::vector<double>& b_factor,
    std::uint64_t cycles, double time_s) {
  std::array<HapticSiteFrame, haptic_site_count> out;
  const Nodes& nodes = sim.system().nodes;
  for (std::size_t s = 0; s < haptic_site_count; ++s) {
    const std::vector<std::size_t>& members = hand.sites[s];
    Vec3d force{}, velocity{}, centre{};
    bool touching = false;
    for (std::size_t m : members) {
      const Vec3d r = reactions[slot_[m]];
      force += r;
      touching = touching || !(r == Vec3d{});
      velocity += hand.velocity[m];
      centre += hand.position[m];
    }
    HapticContact& c = out[s].contact;
    if (touching && !members.empty()) {
      velocity = velocity * (1.0 / double(members.size()));
      centre = centre * (1.0 / double(members.size()));
      c.touching = true;
      c.force = norm(force) * (1.0 / double(cycles));
      // The touched particle: the free particle nearest the site's centre among those within
      // touching distance of one of its particles.
      const NodeState& st = state();
      // A box around the site's particles, as far out as any touch reaches, rejects most
      // nodes with three comparisons.
      Vec3d lo = hand.position[members[0]], hi = lo;
      double reach = 0;
      for (std::size_t m : members) {
        const Vec3d p = hand.position[m];
        lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
        hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
        reach = std::max(reach, nodes.radius[hand.nodes[m]]);
      }
      reach += max_radius_ + 0.5;
      double best = 1e300;
      for (std::uint32_t i = 0; i < nodes.size(); ++i) {
        const Vec3d p = st.position[i];
        if (p.x < lo.x - reach || p.x > hi.x + reach || p.y < lo.y - reach || p.y > hi.y + reach ||
            p.z < lo.z - reach || p.z > hi.z + reach)
          continue;
        if (nodes.kind[i] != NodeKind::particle || nodes.fixed[i]) continue;
        bool near = false;
        for (std::size_t m : members)
          near = near || norm(st.position[i] - hand.position[m]) <
                             nodes.radius[i] + nodes.radius[hand.nodes[m]] + 0.5;
        if (!near) continue;
        const double d = norm(st.position[i] - centre);
        if (d < best) best = d, out[s].touched = i;
      }
      Vec3d relative = velocity;
      if (out[s].touched != RunStatus::no_node) {
        relative = velocity - st.velocity[out[s].touched];
        c.b_factor = b_factor[out[s].touched];
      }
      // Along the surface: without the component along the contact normal.
      const double f = norm(force);
      const Vec3d n = f > 0 ? force * (1.0 / f) : Vec3d{};
      c.sliding_speed = norm(relative - n * dot(relative, n));
    }
    out[s].command = renderers_[s].frame(c, time_s);
  }
  return out;
}

}  // namespace tsg
