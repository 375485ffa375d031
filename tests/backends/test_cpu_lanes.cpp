// The cpu backend's lanes (AVX-512) give what the scalar physics gives, bit for bit.
#include <gtest/gtest.h>

#include <cstring>

#include "backends/random_scene.h"
#include "backends/cpu_lanes.h"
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

}  // namespace
}  // namespace tsg
