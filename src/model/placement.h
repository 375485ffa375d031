// Where copies of an object go: a lattice of copies, or copies at random positions and
// orientations in a box, none overlapping anything placed before.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <unordered_map>
#include <vector>

#include "core/system.h"
#include "model/object.h"

namespace tsg {

// A straight object's first particle and its axis.
struct Pose {
  Vec3d origin{};
  Vec3d direction{1, 0, 0};
};

// Builds one copy at a pose into the system, with the given object id.
using BuildCopy = std::function<ObjectNodes(System&, const Pose&, std::uint32_t)>;

// The particles already in the scene, for overlap tests.
class Occupancy {
 public:
  // `reach`: the largest centre distance at which two particles can overlap (twice the largest
  // radius) plus the wanted gap.
  explicit Occupancy(double reach);
  bool overlaps(const System& system, const ObjectNodes& obj) const;
  void add(const System& system, const ObjectNodes& obj);

 private:
  std::int64_t key(Vec3d x) const;
  double reach_;
  std::unordered_map<std::int64_t, std::vector<Vec3d>> cells_;
};

// count[0] x count[1] x count[2] copies, origins `spacing` apart along x, y, z from `first`.
std::vector<Pose> lattice_poses(std::array<std::uint32_t, 3> count, Vec3d spacing, Pose first);

struct RandomPlacement {
  std::uint32_t count = 1;
  Vec3d box_min{}, box_max{};
  std::uint64_t seed = 1;
  std::uint32_t tries_per_copy = 1000;
};

// Adds `count` copies, each with every particle inside the box and none overlapping `occupied`
// (which they join). Reproducible for a seed. Throws ParameterError naming how many copies fit
// when a copy finds no free place in tries_per_copy tries.
std::vector<ObjectNodes> place_random(System& system, const RandomPlacement& p,
                                      const BuildCopy& build, double length, std::uint32_t first_id,
                                      Occupancy& occupied);

}  // namespace tsg
