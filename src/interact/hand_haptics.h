// From a particle hand's contacts to the glove (SPEC section 5): per haptic site and frame, the
// contact force its particles felt (summed over the frame's cycles by the engine), its speed
// along the touched surface and the touched particle's B-factor, rendered into one command per
// glove part. docs/haptics.md gives the mappings.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "core/simulation.h"
#include "interact/haptic_rendering.h"
#include "interact/particle_hand.h"

namespace tsg {

struct HapticSiteFrame {
  HapticContact contact;
  HapticCommand command;
  std::uint32_t touched = RunStatus::no_node;  // the particle the site presses on most
};

class HandHaptics {
 public:
  // `parts`: the glove part ID of each site (thumb, index, middle, ring, little, wrist).
  HandHaptics(const Simulation& sim, const ParticleHand& hand,
              std::array<std::uint8_t, haptic_site_count> parts, HapticMapping mapping);

  // After a frame of `cycles` cycles ending at time_s. `reactions` is sim.fixed_reactions();
  // `state` gives the simulation's state, asked for only when a site touched something;
  // `b_factor` holds each node's B-factor (Angstrom^2) for the amplitude.
  std::array<HapticSiteFrame, haptic_site_count> frame(
      const Simulation& sim, const ParticleHand& hand, const std::vector<Vec3d>& reactions,
      const std::function<const NodeState&()>& state, const std::vector<double>& b_factor,
      std::uint64_t cycles, double time_s);

 private:
  std::vector<std::size_t> slot_;  // per hand particle: its index among the fixed nodes
  std::vector<HapticRenderer> renderers_;
  double max_radius_ = 0;  // of any node: how far a touch can reach
};

}  // namespace tsg
