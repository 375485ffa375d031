#include "interact/particle_hand.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"

namespace tsg {
namespace {

struct Bone {
  HandJoint from, to;
  HapticSite site;  // haptic_site_count: none
};

// The bones particles are put on: the palm's rays from the wrist, then each finger from its
// metacarpal to its tip. A fingertip site is the finger's last bone.
constexpr std::array<Bone, 24> bones{{
    {wrist, thumb_metacarpal, wrist_site},
    {wrist, index_metacarpal, wrist_site},
    {wrist, middle_metacarpal, wrist_site},
    {wrist, ring_metacarpal, wrist_site},
    {wrist, little_metacarpal, wrist_site},
    {thumb_metacarpal, thumb_proximal, haptic_site_count},
    {thumb_proximal, thumb_distal, haptic_site_count},
    {thumb_distal, thumb_tip, thumb_site},
    {index_metacarpal, index_proximal, haptic_site_count},
    {index_proximal, index_intermediate, haptic_site_count},
    {index_intermediate, index_distal, haptic_site_count},
    {index_distal, index_tip, index_site},
    {middle_metacarpal, middle_proximal, haptic_site_count},
    {middle_proximal, middle_intermediate, haptic_site_count},
    {middle_intermediate, middle_distal, haptic_site_count},
    {middle_distal, middle_tip, middle_site},
    {ring_metacarpal, ring_proximal, haptic_site_count},
    {ring_proximal, ring_intermediate, haptic_site_count},
    {ring_intermediate, ring_distal, haptic_site_count},
    {ring_distal, ring_tip, ring_site},
    {little_metacarpal, little_proximal, haptic_site_count},
    {little_proximal, little_intermediate, haptic_site_count},
    {little_intermediate, little_distal, haptic_site_count},
    {little_distal, little_tip, little_site},
}};

bool is_tip(HandJoint j) {
  return j == thumb_tip || j == index_tip || j == middle_tip || j == ring_tip || j == little_tip;
}

double radius_at(const HandSkeleton& s, const ParticleHand::Particle& p, const HandConfig& c) {
  return (s[p.from].radius * (1 - p.t) + s[p.to].radius * p.t) * c.scale * c.size;
}

}  // namespace

template <>
const ParameterTable<HandConfig>& parameters<HandConfig>() {
  using H = HandConfig;
  static const ParameterTable<H> table{
      "hands",
      {{"scale", &H::scale, "diameters/m", Range{0, 1e9, true, false},
        "simulation lengths per metre of tracking space"},
       {"origin", &H::origin, "diameters", coordinate,
        "where the tracking origin lies in the simulation"},
       {"size", &H::size, "", positive, "particle radius = joint radius x scale x size"},
       {"contact_scale", &H::contact_scale, "", non_negative,
        "hand contacts are this many times the scene's collision_strength"},
       {"spacing", &H::spacing, "radii", positive,
        "neighbouring particles on a bone at most this many radii apart"}}};
  return table;
}

void validate(const HandConfig& c) { check_ranges(c, "hands: "); }

const char* to_string(HapticSite site) {
  constexpr const char* names[] = {"thumb", "index", "middle", "ring", "little", "wrist"};
  return site < haptic_site_count ? names[site] : "?";
}

Vec3d to_simulation(const HandConfig& c, Vec3d p) { return c.origin + p * c.scale; }

ParticleHand add_particle_hand(System& system, Hand side, const HandSkeleton& skeleton,
                               const HandConfig& config, std::uint32_t object_id) {
  validate(config);
  ParticleHand hand;
  hand.side = side;
  for (const Bone& b : bones) {
    const double length = norm(skeleton[b.to].position - skeleton[b.from].position) * config.scale;
    const double r = std::min(skeleton[b.from].radius, skeleton[b.to].radius) * config.scale *
                     config.size;
    if (!(r > 0))
      throw ParameterError(std::string("hand skeleton: joint radius of the ") + to_string(side) +
                           " hand must be > 0 (is the hand tracked at the start?)");
    const int n = std::max(1, int(std::ceil(length / (config.spacing * r))));
    const int last = is_tip(b.to)
                         ? n
                         : n - 1;  // a tip ends its finger; other joints start the next bone
    for (int k = 0; k <= last; ++k) {
      if (b.site < haptic_site_count) hand.sites[b.site].push_back(hand.layout.size());
      hand.layout.push_back({b.from, b.to, double(k) / n});
    }
  }
  hand.position = particle_positions(hand, skeleton, config);
  hand.velocity.assign(hand.layout.size(), {});
  for (std::size_t i = 0; i < hand.layout.size(); ++i) {
    const std::uint32_t node = system.nodes.add(NodeKind::particle, hand.position[i],
                                                radius_at(skeleton, hand.layout[i], config),
                                                object_id, true);
    system.nodes.contact_scale[node] = config.contact_scale;
    hand.nodes.push_back(node);
  }
  return hand;
}

std::vector<Vec3d> particle_positions(const ParticleHand& hand, const HandSkeleton& skeleton,
                                      const HandConfig& config) {
  std::vector<Vec3d> out(hand.layout.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    const ParticleHand::Particle& p = hand.layout[i];
    out[i] = to_simulation(config,
                           skeleton[p.from].position * (1 - p.t) + skeleton[p.to].position * p.t);
  }
  return out;
}

void follow(Simulation& sim, ParticleHand& hand, const HandSkeleton& next, const HandConfig& config,
            std::uint64_t cycles) {
  if (cycles == 0) throw ParameterError("hands: a frame needs at least one cycle");
  const std::vector<Vec3d> target = particle_positions(hand, next, config);
  std::vector<KinematicMove> moves(target.size());
  for (std::size_t i = 0; i < target.size(); ++i) {
    hand.velocity[i] = (target[i] - hand.position[i]) * (1.0 / double(cycles));
    moves[i] = {hand.nodes[i], hand.position[i], hand.velocity[i]};
  }
  sim.move_fixed(moves);
  hand.position = target;
}

void place(Simulation& sim, ParticleHand& hand, const HandSkeleton& next,
           const HandConfig& config) {
  hand.position = particle_positions(hand, next, config);
  std::vector<KinematicMove> moves(hand.position.size());
  for (std::size_t i = 0; i < moves.size(); ++i) {
    hand.velocity[i] = {};
    moves[i] = {hand.nodes[i], hand.position[i], {}};
  }
  sim.move_fixed(moves);
}

}  // namespace tsg
