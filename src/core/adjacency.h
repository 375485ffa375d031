// Springs as a per-node adjacency (CSR): for node n the entries [offset[n], offset[n+1]) hold
// (other node, rest length, constant felt by n, role). Each node gathers its own spring force,
// with no atomics, and the two ends of a spring may feel different constants.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/hd.h"
#include "core/system.h"

namespace tsg {

// Whether node n has a spring to node m, in a CSR of (offset, other).
TSG_HD bool joined(const std::uint32_t* offset, const std::uint32_t* other, std::uint32_t n,
                   std::uint32_t m) {
  for (std::uint32_t e = offset[n]; e < offset[n + 1]; ++e)
    if (other[e] == m) return true;
  return false;
}

template <class R>
struct SpringAdjacency {
  std::vector<std::uint32_t> offset;  // node count + 1
  std::vector<std::uint32_t> other;
  std::vector<R> rest;
  std::vector<R> k;
  std::vector<SpringRole> role;

  // Entries of a node appear in the order of the springs that made them.
  static SpringAdjacency build(std::span<const Spring> springs, std::size_t node_count) {
    SpringAdjacency a;
    a.offset.assign(node_count + 1, 0);
    for (const Spring& s : springs) {
      ++a.offset[s.a + 1];
      ++a.offset[s.b + 1];
    }
    for (std::size_t n = 0; n < node_count; ++n) a.offset[n + 1] += a.offset[n];
    const std::size_t entries = a.offset[node_count];
    a.other.resize(entries);
    a.rest.resize(entries);
    a.k.resize(entries);
    a.role.resize(entries);
    std::vector<std::uint32_t> fill(a.offset.begin(), a.offset.end() - 1);
    auto put = [&](std::uint32_t n, std::uint32_t other, double rest, double k, SpringRole r) {
      const std::uint32_t e = fill[n]++;
      a.other[e] = other;
      a.rest[e] = R(rest);
      a.k[e] = R(k);
      a.role[e] = r;
    };
    for (const Spring& s : springs) {
      put(s.a, s.b, s.rest, s.k_a, s.role_a);
      put(s.b, s.a, s.rest, s.k_b, s.role_b);
    }
    return a;
  }
};

// The springs whose ends are both particles (the pairs a neighbour list may hold) as a CSR of
// (offset, other) over all nodes: what the list's exclusion of bonded pairs scans, the two or so
// neighbours of a filament's particle where its springs to anchors are ten or more.
struct ParticleBonds {
  std::vector<std::uint32_t> offset;  // node count + 1
  std::vector<std::uint32_t> other;

  static ParticleBonds build(std::span<const Spring> springs,
                             std::span<const std::uint8_t> is_particle) {
    ParticleBonds b;
    const std::size_t node_count = is_particle.size();
    b.offset.assign(node_count + 1, 0);
    const auto between = [&](const Spring& s) { return is_particle[s.a] && is_particle[s.b]; };
    for (const Spring& s : springs)
      if (between(s)) ++b.offset[s.a + 1], ++b.offset[s.b + 1];
    for (std::size_t n = 0; n < node_count; ++n) b.offset[n + 1] += b.offset[n];
    b.other.resize(b.offset[node_count]);
    std::vector<std::uint32_t> fill(b.offset.begin(), b.offset.end() - 1);
    for (const Spring& s : springs)
      if (between(s)) b.other[fill[s.a]++] = s.b, b.other[fill[s.b]++] = s.a;
    return b;
  }
};

}  // namespace tsg
