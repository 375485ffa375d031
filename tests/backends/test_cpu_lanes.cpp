// The cpu backend's lanes (AVX-512) give what the scalar physics gives, bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "backends/random_scene.h"
#include "backends/cpu_lanes.h"
#include "core/neighbour_list.h"
#include "core/physics.h"

namespace tsg {
namespace {

bool same_bits(Vec3f a, Vec3f b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// 7^3 = 343 nodes (the last slice partly empty), rows of 0 to 6 entries, and two springs
// whose ends coincide (no force, and no NaN, through the padding and the real rows alike).
TEST(SpringSlices, GatherEqualsTheRowSumsBitForBit) {
  if (!cpu_lanes_supported()) GTEST_SKIP() << "this processor has no AVX-512 Foundation";
  test::RandomScene scene = test::random_scene(11);
  std::vector<Vec3f> x;
  for (const Vec3d& p : scene.system.nodes.position) x.push_back(Vec3f(p));
  const std::size_t count = x.size();
  x[5] = x[6];
  scene.system.springs.push_back({5, 6, 0.5, 0.1, 0.1, SpringRole::particle_particle,
                                  SpringRole::particle_particle});
  std::vector<Vec3f> contact(count);
  for (std::size_t i = 0; i < count; ++i) contact[i] = {0.001f * float(i % 7), -1e-3f, 0};
  const auto rows = SpringAdjacency<float>::build(scene.system.springs, count);
  const SpringSlices slices = SpringSlices::build(rows, count);
  ASSERT_EQ(slices.slices(), (count + 15) / 16);
  ASSERT_NE(count % 16, 0u);

  std::size_t padded = 0, differ = 0;
  for (std::size_t s = 0; s < slices.slices(); ++s) {
    const std::uint32_t width = (slices.start[s + 1] - slices.start[s]) / 16;
    Vec3f f[SpringSlices::lanes];
    add_slice_springs(slices, s, x.data(), count, contact.data(), f);
    for (std::size_t i = s * 16; i < std::min(count, s * 16 + 16); ++i) {
      const Vec3f expected = add_springs(contact[i], x[i], x.data(), rows.other.data(),
                                         rows.rest.data(), rows.k.data(), rows.offset[i],
                                         rows.offset[i + 1]);
      padded += rows.offset[i + 1] - rows.offset[i] < width;
      if (!same_bits(f[i - s * 16], expected)) ++differ;
      EXPECT_TRUE(is_finite(f[i - s * 16])) << "node " << i;
    }
  }
  EXPECT_EQ(differ, 0u);
  EXPECT_GT(padded, count / 2);  // most rows are shorter than their slice: padding is tested
}

// Candidates at distances spread around the reach (some exactly on it, one not a number), in
// every count from 1 to 16: the bits are the scalar test's answers and nothing past n is set.
TEST(CpuLanes, WithinReachBitsAreTheScalarTest) {
  if (!cpu_lanes_supported()) GTEST_SKIP() << "this processor has no AVX-512 Foundation";
  const float skin = 0.8f;
  const SortedParticle<float> p{{0.3f, -0.2f, 1.1f}, 0.5f};
  std::vector<SortedParticle<float>> q(16);
  std::uint32_t counter = 0, within = 0, beyond = 0;
  for (int trial = 0; trial < 200; ++trial) {
    for (SortedParticle<float>& c : q) {
      const Philox4 w = random_words(3, counter++, 0);
      c.r = 0.3f + 0.4f * open_unit<float>(w.v[3]);
      const float reach = p.r + c.r + skin;
      c.x = p.x + Vec3f{symmetric_unit<float>(w.v[0]), symmetric_unit<float>(w.v[1]),
                        symmetric_unit<float>(w.v[2])} * (1.5f * reach);
    }
    q[trial % 16].x = p.x + Vec3f{p.r + q[trial % 16].r + skin, 0, 0};  // on the reach
    if (trial % 7 == 0) q[(trial + 3) % 16].x.y = std::nanf("");
    const std::uint32_t n = std::uint32_t(trial % 16) + 1;
    const std::uint32_t bits = within_reach_bits(q.data(), n, p, skin);
    std::uint32_t expected = 0;
    for (std::uint32_t t = 0; t < n; ++t)
      if (within_reach(p.x, p.r, q[t].x, q[t].r, skin)) expected |= 1u << t;
    EXPECT_EQ(bits, expected) << "trial " << trial;
    within += std::uint32_t(__builtin_popcount(expected));
    beyond += n - std::uint32_t(__builtin_popcount(expected));
  }
  EXPECT_GT(within, 200u);  // both answers occur often
  EXPECT_GT(beyond, 200u);
}

}  // namespace
}  // namespace tsg
