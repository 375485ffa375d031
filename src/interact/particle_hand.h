// Particle hands (SPEC section 5): kinematic particles along the bones of a tracked hand that
// push objects harder than objects push each other and are never pushed back; and the particle
// groups of the six haptic sites (five fingertips and the wrist). docs/haptics.md.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/parameters.h"
#include "core/simulation.h"
#include "interact/hand_skeleton.h"
#include "interact/tracking.h"

namespace tsg {

// How tracking space (metres) maps into the simulation and how the hand's particles are made.
struct HandConfig {
  double scale = 100;        // simulation lengths per metre of tracking space
  Vec3d origin{};            // where the tracking origin lies in the simulation
  double size = 1;           // particle radius = joint radius x scale x size
  double contact_scale = 4;  // hand contacts are this many times the scene's collision strength
  double spacing = 1;        // neighbouring particles on a bone at most this many radii apart
};
template <>
const ParameterTable<HandConfig>& parameters<HandConfig>();
void validate(const HandConfig& c);  // ParameterError naming the first bad value

enum HapticSite : std::size_t {
  thumb_site,
  index_site,
  middle_site,
  ring_site,
  little_site,
  wrist_site,
  haptic_site_count
};
const char* to_string(HapticSite site);

struct ParticleHand {
  struct Particle {
    HandJoint from, to;  // the bone it sits on
    double t;            // 0 at `from`, 1 at `to`
  };
  Hand side = Hand::right;
  std::vector<Particle> layout;
  std::vector<std::uint32_t> nodes;  // the particles' nodes, in layout order
  // Per haptic site, indices into nodes: a fingertip is its distal bone, the wrist its palm.
  std::array<std::vector<std::size_t>, haptic_site_count> sites;
  std::vector<Vec3d> position;  // where the particles are now (simulation coordinates)
  std::vector<Vec3d> velocity;  // and the velocity they move with until the next frame
};

// The point of tracking space `p` in the simulation.
Vec3d to_simulation(const HandConfig& c, Vec3d p);

// Adds a hand's particles to the system as fixed (kinematic) particles of object `object_id`,
// placed on `skeleton`, with the hand's contact scale. The number of particles per bone
// follows from the skeleton's bone lengths and joint radii and stays fixed.
ParticleHand add_particle_hand(System& system, Hand side, const HandSkeleton& skeleton,
                               const HandConfig& config, std::uint32_t object_id);

// Where the hand's particles sit on a skeleton.
std::vector<Vec3d> particle_positions(const ParticleHand& hand, const HandSkeleton& skeleton,
                                      const HandConfig& config);

// Sets the hand moving so that after `cycles` cycles its particles sit on `next`, each along a
// straight line at constant velocity (tracking is sampled once per frame).
void follow(Simulation& sim, ParticleHand& hand, const HandSkeleton& next, const HandConfig& config,
            std::uint64_t cycles);
// Puts the hand's particles on `next` at once, at rest.
void place(Simulation& sim, ParticleHand& hand, const HandSkeleton& next, const HandConfig& config);

}  // namespace tsg
