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

  bool joined(std::uint32_t n, std::uint32_t m) const {
    return tsg::joined(offset.data(), other.data(), n, m);
  }
};

}  // namespace tsg
