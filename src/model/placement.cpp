#include "model/placement.h"

#include <cmath>
#include <random>
#include <string>

#include "core/error.h"

namespace tsg {
namespace {

constexpr double pi = 3.14159265358979323846;

// Uniform on [0, 1) from the engine's bits (std distributions differ between libraries).
double unit(std::mt19937_64& g) { return double(g() >> 11) * 0x1.0p-53; }

// Appends `part` (built on its own, node indices from 0) to `system`; shifts `obj` to match.
void append(System& system, const System& part, ObjectNodes& obj) {
  const auto offset = std::uint32_t(system.nodes.size());
  Nodes& n = system.nodes;
  const Nodes& m = part.nodes;
  n.position.insert(n.position.end(), m.position.begin(), m.position.end());
  n.velocity.insert(n.velocity.end(), m.velocity.begin(), m.velocity.end());
  n.radius.insert(n.radius.end(), m.radius.begin(), m.radius.end());
  n.kind.insert(n.kind.end(), m.kind.begin(), m.kind.end());
  n.fixed.insert(n.fixed.end(), m.fixed.begin(), m.fixed.end());
  n.object.insert(n.object.end(), m.object.begin(), m.object.end());
  n.contact_scale.insert(n.contact_scale.end(), m.contact_scale.begin(), m.contact_scale.end());
  n.drag_length.insert(n.drag_length.end(), m.drag_length.begin(), m.drag_length.end());
  obj.first_spring += system.springs.size();
  for (Spring sp : part.springs) {
    sp.a += offset;
    sp.b += offset;
    system.springs.push_back(sp);
  }
  for (std::uint32_t& i : obj.particles) i += offset;
  for (auto& set : obj.anchor_sets)
    for (std::uint32_t& i : set) i += offset;
}

}  // namespace

Occupancy::Occupancy(double reach) : reach_(reach) {
  if (!(reach > 0)) throw ParameterError("placement: overlap reach must be > 0");
}

std::int64_t Occupancy::key(Vec3d x) const {
  const auto c = [&](double v) { return std::int64_t(std::floor(v / reach_)) & 0x1FFFFF; };
  return (c(x.x) << 42) | (c(x.y) << 21) | c(x.z);
}

bool Occupancy::overlaps(const System& system, const ObjectNodes& obj) const {
  for (std::uint32_t n : obj.particles) {
    const Vec3d x = system.nodes.position[n];
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto it = cells_.find(key(x + Vec3d{double(dx), double(dy), double(dz)} * reach_));
          if (it == cells_.end()) continue;
          for (const Vec3d& y : it->second)
            if (norm(y - x) < reach_) return true;
        }
  }
  return false;
}

void Occupancy::add(const System& system, const ObjectNodes& obj) {
  for (std::uint32_t n : obj.particles)
    cells_[key(system.nodes.position[n])].push_back(system.nodes.position[n]);
}

std::vector<Pose> lattice_poses(std::array<std::uint32_t, 3> count, Vec3d spacing, Pose first) {
  std::vector<Pose> out;
  for (std::uint32_t z = 0; z < count[2]; ++z)
    for (std::uint32_t y = 0; y < count[1]; ++y)
      for (std::uint32_t x = 0; x < count[0]; ++x)
        out.push_back(
            {first.origin + Vec3d{x * spacing.x, y * spacing.y, z * spacing.z}, first.direction});
  return out;
}

std::vector<ObjectNodes> place_random(System& system, const RandomPlacement& p,
                                      const BuildCopy& build, double length, std::uint32_t first_id,
                                      Occupancy& occupied) {
  const Vec3d size = p.box_max - p.box_min;
  if (!(size.x > 0 && size.y > 0 && size.z > 0))
    throw ParameterError("random placement: box_max must exceed box_min on every axis");
  std::mt19937_64 g(p.seed);
  std::vector<ObjectNodes> out;
  for (std::uint32_t copy = 0; copy < p.count; ++copy) {
    bool placed = false;
    for (std::uint32_t t = 0; t < p.tries_per_copy && !placed; ++t) {
      const Vec3d centre = p.box_min + Vec3d{unit(g) * size.x, unit(g) * size.y, unit(g) * size.z};
      const double z = 2 * unit(g) - 1, phi = 2 * pi * unit(g), s = std::sqrt(1 - z * z);
      const Vec3d dir{s * std::cos(phi), s * std::sin(phi), z};
      System trial;  // built alone, appended when it fits
      ObjectNodes obj = build(trial, {centre - dir * (0.5 * length), dir}, first_id + copy);
      bool inside = true;
      for (std::uint32_t n : obj.particles) {
        const Vec3d x = trial.nodes.position[n];
        inside = inside && x.x >= p.box_min.x && x.y >= p.box_min.y && x.z >= p.box_min.z &&
                 x.x <= p.box_max.x && x.y <= p.box_max.y && x.z <= p.box_max.z;
      }
      if (!inside || occupied.overlaps(trial, obj)) continue;
      occupied.add(trial, obj);
      append(system, trial, obj);
      out.push_back(obj);
      placed = true;
    }
    if (!placed)
      throw ParameterError("random placement: only " + std::to_string(copy) + " of " +
                           std::to_string(p.count) + " copies fit in the box without overlap (" +
                           std::to_string(p.tries_per_copy) +
                           " tries for the next); enlarge the box or place fewer");
  }
  return out;
}

}  // namespace tsg
