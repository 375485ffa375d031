// The per-node physics of the engine, written once for every backend (reference in double,
// cpu in float, cuda on the device). docs/model.md states each formula and its derivation.
// Units: length = particle diameter, mass = particle mass, time = one compute cycle; a force is
// the velocity increment it gives in one cycle.
#pragma once

#include <cstdint>

#include "core/hd.h"
#include "core/philox.h"
#include "core/vec3.h"

namespace tsg {

// Hooke spring felt by node i from node j: k (|d| - rest) d/|d|, d = x_j - x_i.
// Coincident ends have no direction and give no force. Written without a branch, so that R may
// also be a SIMD lane type (backends/cpu_lanes_avx512.cpp: sixteen nodes at once).
template <class R>
TSG_HD Vec3<R> spring_force(Vec3<R> xi, Vec3<R> xj, R rest, R k) {
  const Vec3<R> d = xj - xi;
  const R len = norm(d);
  return choose(len == R(0), Vec3<R>{}, d * (k * (len - rest) / len));
}

// Both ends of one spring at once, whose end a pulls with k_a and end b with k_b (the thesis's
// k_ap != k_pa): `on_a` is spring_force(xa, xb, rest, k_a) and `on_b` spring_force(xb, xa, rest,
// k_b), bit for bit (xa - xb is -(xb - xa) exactly, and its length the same), with one length.
template <class R>
struct SpringEnds {
  Vec3<R> on_a, on_b;
};
template <class R>
TSG_HD SpringEnds<R> spring_forces(Vec3<R> xa, Vec3<R> xb, R rest, R k_a, R k_b) {
  const Vec3<R> d = xb - xa;
  const R len = norm(d);
  if (len == R(0)) return {};
  return {d * (k_a * (len - rest) / len), -(d * (k_b * (len - rest) / len))};
}

// Repulsive Lennard-Jones (the attractive part removed, WCA form), scaled so that it acts only
// while the particles overlap (r < R = r_i + r_j) and its stiffness at first touch is
// `strength`:  F(r) = strength R^2 / (6 r) * q (q - 1),  q = (R/r)^6.
// Returns the magnitude (>= 0) capped at `cap`; `capped` tells whether the cap acted.
template <class R>
TSG_HD R contact_force_magnitude(R r, R touch, R strength, R cap, bool& capped) {
  capped = false;
  if (r >= touch) return R(0);
  if (r <= R(0)) {
    capped = true;
    return cap;
  }
  const R s = touch / r;
  const R s2 = s * s;
  const R q = s2 * s2 * s2;
  const R f = strength * touch * s * q * (q - R(1)) / R(6);
  if (f > cap) {
    capped = true;
    return cap;
  }
  return f;
}

// Potential energy of one contact (uncapped): U(r) = strength R^2 / 72 * (q - 1)^2, dU/dr = -F.
template <class R>
TSG_HD R contact_energy(R r, R touch, R strength) {
  if (r >= touch) return R(0);
  const R s = touch / r;
  const R s2 = s * s;
  const R q = s2 * s2 * s2;
  return strength * touch * touch * (q - R(1)) * (q - R(1)) / R(72);
}

// The contact strength of a pair: the stronger node's factor sets it (docs/model.md, hands).
template <class R>
TSG_HD R pair_strength(R collision_strength, R scale_i, R scale_j) {
  return collision_strength * (scale_i > scale_j ? scale_i : scale_j);
}

// Contact force on particle i from particle j (radii sum `touch`). Exactly antisymmetric:
// swapping (i, xi) with (j, xj) negates it. Coincident centres are pushed apart along x, the
// lower index towards -x, so even that case is deterministic and momentum-conserving.
template <class R>
TSG_HD Vec3<R> contact_force(Vec3<R> xi, Vec3<R> xj, std::uint32_t i, std::uint32_t j, R touch,
                             R strength, R cap, bool& touching, bool& capped) {
  const Vec3<R> d = xi - xj;
  const R r2 = dot(d, d);
  touching = r2 < touch * touch;
  capped = false;
  if (!touching) return {};
  const R r = std::sqrt(r2);
  const R f = contact_force_magnitude(r, touch, strength, cap, capped);
  if (r == R(0)) return {i < j ? -f : f, R(0), R(0)};
  return d * (f / r);
}

// Trap spring pulling a node towards a target point.
template <class R>
TSG_HD Vec3<R> trap_force(Vec3<R> x, Vec3<R> target, R stiffness) {
  return (target - x) * stiffness;
}

// Half-width of the uniform Brownian kick per component. With keep = 1 - drag the update
// v' = keep (v + xi) has stationary variance <v^2> = keep^2 s^2 / (1 - keep^2) for a kick of
// variance s^2; setting it to kT (unit mass) gives s^2 = kT (1 - keep^2) / keep^2. A uniform
// variable on (-w, w) has variance w^2/3, so w = sqrt(3 s^2). Zero when drag == 0.
template <class R>
TSG_HD R brownian_half_width(R kT, R drag) {
  const R keep = R(1) - drag;
  return std::sqrt(R(3) * kT * (R(1) - keep * keep)) / keep;
}

// The Brownian kick made of a node's random words in a cycle (or of a lane of nodes' words).
template <class R, class W>
TSG_HD Vec3<R> brownian_kick(const Philox4Of<W>& w, R half_width) {
  return Vec3<R>{symmetric_unit<R>(w.v[0]), symmetric_unit<R>(w.v[1]), symmetric_unit<R>(w.v[2])} *
         half_width;
}

// The Brownian kick of one node in one cycle, addressed by (seed, node, cycle).
template <class R>
TSG_HD Vec3<R> brownian_kick(std::uint64_t seed, std::uint32_t node, std::uint64_t cycle,
                             R half_width) {
  return brownian_kick(random_words(seed, node, cycle), half_width);
}

// The thesis's update (Eq. 4-5): v <- (v + F)(1 - drag), x <- x + v.
template <class R>
TSG_HD void integrate(Vec3<R>& x, Vec3<R>& v, Vec3<R> force, R keep) {
  v = (v + force) * keep;
  x += v;
}

// Adds to f the springs node i feels from its CSR entries [begin, end) (core/adjacency.h), in
// entry order (a backend's sums do not depend on its threads).
template <class R>
TSG_HD Vec3<R> add_springs(Vec3<R> f, Vec3<R> xi, const Vec3<R>* x, const std::uint32_t* other,
                           const R* rest, const R* k, std::uint32_t begin, std::uint32_t end) {
  for (std::uint32_t e = begin; e < end; ++e) f += spring_force(xi, x[other[e]], rest[e], k[e]);
  return f;
}

// What a free node feels from outside the system, added to f in the order of every backend: its
// traps' pull plus gravity, then its constant force (`external()`, only if `has_external`),
// then its Brownian kick (`kick()`, only if `kicked`), so that nothing absent is read or drawn.
template <class R, class External, class Kick>
TSG_HD void add_outside(Vec3<R>& f, Vec3<R> traps, Vec3<R> gravity, bool has_external,
                        const External& external, bool kicked, const Kick& kick) {
  f += traps + gravity;
  if (has_external) f += external();
  if (kicked) f += kick();
}

// One node's cycle once `f`, what it feels from other nodes (contacts and springs), is summed.
// A free node adds the forces from outside (`outside(f)`, which calls add_outside) and takes
// the update. A fixed node (`reaction` not null) is kinematic: f goes
// to its reaction and it moves by its own velocity, x <- x + v.
template <class R, class Outside>
TSG_HD void step_node(Vec3<R>& x, Vec3<R>& v, Vec3<R> f, Vec3<R>* reaction, R keep,
                      Outside outside) {
  if (reaction) {
    *reaction += f;
    x += v;
    return;
  }
  outside(f);
  integrate(x, v, f, keep);
}

}  // namespace tsg
