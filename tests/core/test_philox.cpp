#include <gtest/gtest.h>

#include "core/philox.h"

namespace tsg {
namespace {

// Known-answer vectors of Philox4x32-10 from the Random123 distribution (kat_vectors).
TEST(Philox, KnownAnswers) {
  struct Kat {
    Philox4 ctr;
    std::uint32_t k0, k1;
    Philox4 expected;
  };
  const Kat kats[] = {
      {{{0, 0, 0, 0}}, 0, 0, {{0x6627e8d5, 0xe169c58d, 0xbc57ac4c, 0x9b00dbd8}}},
      {{{0xffffffff, 0xffffffff, 0xffffffff, 0xffffffff}},
       0xffffffff,
       0xffffffff,
       {{0x408f276d, 0x41c83b0e, 0xa20bc7c6, 0x6d5451fd}}},
      {{{0x243f6a88, 0x85a308d3, 0x13198a2e, 0x03707344}},
       0xa4093822,
       0x299f31d0,
       {{0xd16cfe09, 0x94fdcceb, 0x5001e420, 0x24126ea1}}},
  };
  for (const Kat& k : kats) {
    const Philox4 out = philox4x32_10(k.ctr, k.k0, k.k1);
    for (int i = 0; i < 4; ++i) EXPECT_EQ(out.v[i], k.expected.v[i]) << "word " << i;
  }
}

TEST(Philox, UnitMappingsStayInsideOpenIntervals) {
  for (std::uint32_t w : {0u, 1u, 0x7fffffffu, 0x80000000u, 0xfffffffeu, 0xffffffffu}) {
    EXPECT_GT(symmetric_unit<float>(w), -1.0f);
    EXPECT_LT(symmetric_unit<float>(w), 1.0f);
    EXPECT_GT(symmetric_unit<double>(w), -1.0);
    EXPECT_LT(symmetric_unit<double>(w), 1.0);
    EXPECT_GT(open_unit<float>(w), 0.0f);
    EXPECT_LT(open_unit<float>(w), 1.0f);
  }
  // symmetric: the extreme words map to opposite values
  EXPECT_EQ(symmetric_unit<double>(0x80000000u), -symmetric_unit<double>(0x7fffffffu));
}

// Moments of the Brownian variates: mean 0 and variance 1/3 for the symmetric unit, over
// 4 x 10^5 values (standard error of the variance ~ 5e-4, tolerance 3e-3).
TEST(Philox, SymmetricUnitHasMeanZeroAndVarianceOneThird) {
  double sum = 0, sum2 = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const Philox4 w = random_words(7, std::uint32_t(i), 3);
    for (std::uint32_t word : w.v) {
      const double x = symmetric_unit<double>(word);
      sum += x;
      sum2 += x * x;
    }
  }
  EXPECT_NEAR(sum / (4.0 * n), 0.0, 3e-3);
  EXPECT_NEAR(sum2 / (4.0 * n), 1.0 / 3.0, 3e-3);
}

TEST(Philox, StreamsOfSeedNodeAndCycleDiffer) {
  const Philox4 a = random_words(1, 5, 9), b = random_words(2, 5, 9), c = random_words(1, 6, 9),
                d = random_words(1, 5, 10), e = random_words(1, 5, 9ull + (1ull << 32));
  for (const Philox4& other : {b, c, d, e}) EXPECT_NE(a.v[0], other.v[0]);
}

}  // namespace
}  // namespace tsg
