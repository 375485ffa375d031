#include <gtest/gtest.h>

#include "core/adjacency.h"

namespace tsg {
namespace {

TEST(SpringAdjacency, EachEndFeelsItsOwnConstant) {
  const std::vector<Spring> springs{
      {0, 2, 1.5, 0.3, 0.05, SpringRole::anchor_particle, SpringRole::particle_anchor},
      {1, 2, 1.0, 0.2, 0.2, SpringRole::particle_particle, SpringRole::particle_particle},
  };
  const auto a = SpringAdjacency<float>::build(springs, 4);
  EXPECT_EQ(a.offset, (std::vector<std::uint32_t>{0, 1, 2, 4, 4}));
  EXPECT_EQ(a.other[0], 2u);
  EXPECT_FLOAT_EQ(a.k[0], 0.3f);
  EXPECT_EQ(a.role[0], SpringRole::anchor_particle);
  // node 2 has two entries, in spring order
  EXPECT_EQ(a.other[2], 0u);
  EXPECT_FLOAT_EQ(a.k[2], 0.05f);
  EXPECT_EQ(a.role[2], SpringRole::particle_anchor);
  EXPECT_FLOAT_EQ(a.rest[2], 1.5f);
  EXPECT_EQ(a.other[3], 1u);
  EXPECT_TRUE(joined(a.offset.data(), a.other.data(), 2, 1));
  EXPECT_TRUE(joined(a.offset.data(), a.other.data(), 1, 2));
  EXPECT_FALSE(joined(a.offset.data(), a.other.data(), 0, 1));
  EXPECT_FALSE(joined(a.offset.data(), a.other.data(), 3, 0));
}

// The neighbour list's exclusion scans only the springs between particles: node 0 an anchor.
TEST(ParticleBonds, HoldOnlyTheSpringsBetweenParticles) {
  const std::vector<Spring> springs{
      {0, 2, 1.5, 0.3, 0.05, SpringRole::anchor_particle, SpringRole::particle_anchor},
      {1, 2, 1.0, 0.2, 0.2, SpringRole::particle_particle, SpringRole::particle_particle},
      {3, 1, 1.0, 0.2, 0.2, SpringRole::particle_particle, SpringRole::particle_particle},
  };
  const std::vector<std::uint8_t> is_particle{0, 1, 1, 1};
  const ParticleBonds b = ParticleBonds::build(springs, is_particle);
  EXPECT_EQ(b.offset, (std::vector<std::uint32_t>{0, 0, 2, 3, 4}));
  EXPECT_EQ(b.other, (std::vector<std::uint32_t>{2, 3, 1, 1}));  // in spring order
  EXPECT_TRUE(joined(b.offset.data(), b.other.data(), 2, 1));
  EXPECT_TRUE(joined(b.offset.data(), b.other.data(), 1, 3));
  EXPECT_FALSE(joined(b.offset.data(), b.other.data(), 2, 0)) << "a spring to an anchor";
  EXPECT_FALSE(joined(b.offset.data(), b.other.data(), 2, 3));
}

}  // namespace
}  // namespace tsg
