// The neighbour-list skin that tunes itself (core/neighbour_list.h), fed the lives of lists from
// a model of a system: it settles at the cheapest skin of its ladder past a local bump, stays in
// its bounds, does not thicken a crowded list, and learns nothing from a transient.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "core/neighbour_list.h"

namespace tsg::test {
namespace {

// A system as the tuner sees it: how long a list of a given skin lives, how many candidates its
// build tests and how many pairs it holds. Modelled on mt_swarm_512's measured lists
// (docs/performance.md): lives growing steeply with the skin, the filaments' second neighbours
// (one diameter beyond the first) entering the list at skins of about 1, which makes the cost a
// step with a local minimum below it.
struct ModelSystem {
  std::uint64_t members = 51200;
  std::uint64_t life(double skin) const {
    return std::uint64_t(std::lround(13.0 * std::pow(skin / 0.8, 3.3)));
  }
  std::uint64_t candidates(double skin) const { return std::uint64_t(members * (8 + 4 * skin)); }
  std::uint64_t listed(double skin) const {
    return skin < 1.1 ? members / 2
                      : std::uint64_t(double(members) * (4.0 + 0.05 * skin * skin * skin));
  }
  double cost(double skin) const {
    return (SkinTuner::build_cost_per_member * double(members) + double(candidates(skin))) /
               double(life(skin)) +
           SkinTuner::listed_cost * double(listed(skin));
  }
};

// Lives `lists` lists of the model through the tuner; returns the skin it ends at.
double tune(SkinTuner& t, const ModelSystem& m, int lists) {
  for (int i = 0; i < lists; ++i) {
    const double s = t.skin;
    EXPECT_GE(s, SkinTuner::least);
    EXPECT_LE(s, SkinTuner::most);
    t.list_ended(m.life(s), m.members, m.candidates(s), m.listed(s));
  }
  return t.skin;
}

TEST(SkinTuner, SettlesAtTheCheapestSkinOfItsLadderPastALocalMinimum) {
  const ModelSystem m;
  SkinTuner t;
  // The cheapest of the skins the tuner can reach (its start times powers of the step).
  double best = t.skin;
  for (double s = t.skin; s <= SkinTuner::most; s *= SkinTuner::step)
    if (m.cost(s) < m.cost(best)) best = s;
  for (double s = t.skin; s >= SkinTuner::least; s /= SkinTuner::step)
    if (m.cost(s) < m.cost(best)) best = s;
  ASSERT_GT(best, 1.2) << "the model's cheapest skin lies past the bump";
  ASSERT_LT(m.cost(1.0), m.cost(1.25)) << "the model has the local minimum at 1";
  const double settled = tune(t, m, 40);
  EXPECT_NEAR(settled, best, 1e-9 * best);
  // Stays there until it searches again, and finds the same skin again.
  EXPECT_NEAR(tune(t, m, int(SkinTuner::settled_lists) + 20), best, 1e-9 * best);
}

TEST(SkinTuner, ALoneSystemOfFreeParticlesKeepsAThinSkin) {
  // Lives barely growing with the skin and candidates and pairs growing with the cube of the
  // reach (dense Brownian chains): a thicker skin never pays.
  SkinTuner t;
  const std::uint64_t members = 100000;
  for (int i = 0; i < 60; ++i) {
    const double s = t.skin, reach3 = std::pow((1 + s) / 1.8, 3);
    t.list_ended(std::uint64_t(std::lround(9 * s / 0.8)), members,
                 std::uint64_t(17.0 * reach3 * members), std::uint64_t(1.4 * reach3 * members));
  }
  EXPECT_LE(t.skin, 0.8 + 1e-12);
  EXPECT_GE(t.skin, 0.8 / SkinTuner::step - 1e-12);
}

TEST(SkinTuner, LearnsNothingDuringItsWarmupNorFromAListRebuiltAtOnce) {
  const ModelSystem m;
  SkinTuner t;
  const double start = t.skin;
  // Lists living a cycle each (a transient) until the warm-up's cycles have passed.
  for (int i = 0; i + 1 < int(SkinTuner::warmup_cycles); ++i) {
    t.list_ended(1, m.members, m.candidates(start), m.listed(start));
    ASSERT_EQ(t.skin, start) << "list " << i;
  }
  for (int i = 0; i < 10; ++i) t.list_ended(0, m.members, 0, 0);
  EXPECT_EQ(t.skin, start);
  t.list_ended(m.life(start), m.members, m.candidates(start), m.listed(start));
  EXPECT_NE(t.skin, start) << "the first search began once the warm-up was over";
}

TEST(SkinTuner, NeverThickensACrowdedListNorLeavesItsBounds) {
  SkinTuner t;
  const std::uint64_t members = 1000;
  // Cost falling without end as the skin grows, so only the bounds can stop it: first a list
  // crowded with pairs, then one that is not.
  for (int i = 0; i < 300; ++i) {
    const double s = t.skin;
    t.list_ended(std::uint64_t(1e6 * s), members, members,
                 std::uint64_t(SkinTuner::most_listed_per_member * members) + 1);
    EXPECT_LE(t.skin, 0.8 + 1e-12) << "a crowded list is not thickened";
  }
  SkinTuner u;
  for (int i = 0; i < 300; ++i) {
    const double s = u.skin;
    u.list_ended(std::uint64_t(1e6 * s * s * s * s), members, members, 0);
    EXPECT_LE(u.skin, SkinTuner::most);
    EXPECT_GE(u.skin, SkinTuner::least);
  }
  EXPECT_GT(u.skin, SkinTuner::most / SkinTuner::step);
}

}  // namespace
}  // namespace tsg::test
