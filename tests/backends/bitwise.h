// Bit-for-bit equality of two states, for the determinism tests.
#pragma once

#include <cstring>

#include "core/system.h"

namespace tsg::test {

inline bool bitwise_equal(const NodeState& a, const NodeState& b) {
  return a.position.size() == b.position.size() && a.velocity.size() == b.velocity.size() &&
         std::memcmp(a.position.data(), b.position.data(), a.position.size() * sizeof(Vec3d)) ==
             0 &&
         std::memcmp(a.velocity.data(), b.velocity.data(), a.velocity.size() * sizeof(Vec3d)) == 0;
}

}  // namespace tsg::test
