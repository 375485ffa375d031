// The lammps backend's bond types (backends/lammps/spring_types.h): one per kind of spring, and
// what a live change of rest lengths and constants does to them.
#include <gtest/gtest.h>

#if defined(TSG_HAVE_LAMMPS)
#include "backends/lammps/spring_types.h"
#include "core/error.h"

namespace tsg::test {
namespace {

using lammps::Retype;
using lammps::spring_of;
using lammps::SpringTypes;
using lammps::SpringTypesUpdate;

// Six springs of two kinds, one of them named from its higher end (b < a).
std::vector<Spring> two_kinds() {
  std::vector<Spring> s;
  for (std::uint32_t i = 0; i < 3; ++i) s.push_back({2 * i, 2 * i + 1, 1.0, 0.5, 0.1});
  for (std::uint32_t i = 0; i < 2; ++i) s.push_back({10 + i, 20 + i, 2.0, 0.3, 0.3});
  s.push_back({21, 11, 2.0, 0.3, 0.3});
  return s;
}

TEST(SpringTypes, OneTypePerKindOfSpringNamedByTheLowerEnd) {
  std::vector<Spring> springs = two_kinds();
  springs.push_back({31, 30, 1.0, 0.1, 0.5});  // the first kind, seen from its other end
  const SpringTypes t(springs);
  EXPECT_EQ(t.type_of(0), 1);
  EXPECT_EQ(t.type_of(2), 1);
  EXPECT_EQ(t.type_of(3), 2);
  EXPECT_EQ(t.type_of(5), 2);
  EXPECT_EQ(t.type_of(6), 1) << "k_low is the constant at the end of lower id";
  EXPECT_EQ(t.classes()[0].k_low, 0.5);
  EXPECT_EQ(t.classes()[0].k_high, 0.1);
  // Room for as many new kinds again (at least 4096), never more types than springs.
  EXPECT_EQ(t.classes().size(), springs.size());
}

TEST(SpringTypes, AChangeOfAWholeKindRewritesItsTypeInPlace) {
  std::vector<Spring> springs = two_kinds();
  SpringTypes t(springs);
  for (std::size_t s = 0; s < 3; ++s) springs[s].k_a = 0.7;
  const lammps::SpringTypesUpdate u = t.update(springs);
  EXPECT_TRUE(u.retypes.empty());
  EXPECT_EQ(u.classes[0].k_low, 0.7);
  EXPECT_EQ(u.classes[1].rest, 2.0);
}

TEST(SpringTypes, SpringsThatChangeApartFromTheirKindMoveToATypeOfTheirOwn) {
  std::vector<Spring> springs = two_kinds();
  SpringTypes t(springs);
  springs[1].rest = 1.5;  // leaves kind 1 (its other two keep it)
  springs[2].rest = 1.5;  // joins spring 1's new kind
  springs[4].rest = 1.0;  // kind 2's springs 3 and 5 keep theirs
  springs[4].k_a = 0.5;
  springs[4].k_b = 0.1;  // now the first kind's constants
  const lammps::SpringTypesUpdate u = t.update(springs);
  ASSERT_EQ(u.retypes.size(), 3u);
  EXPECT_EQ(u.retypes[0].low, 2u);
  EXPECT_EQ(u.retypes[0].high, 3u);
  EXPECT_EQ(u.retypes[0].from, 1);
  const std::int32_t new_type = u.retypes[0].to;
  EXPECT_GT(new_type, 2);
  EXPECT_EQ(u.classes[std::size_t(new_type - 1)].rest, 1.5);
  EXPECT_EQ(u.retypes[1].to, new_type) << "spring 2 joins spring 1's new kind";
  EXPECT_EQ(u.retypes[2].from, 2);
  EXPECT_EQ(u.retypes[2].to, 1) << "spring 4 moves to the kind it now is";
  EXPECT_EQ(t.type_of(1), new_type);
  EXPECT_EQ(t.type_of(0), 1);
  // Nothing changed again: no retypes.
  EXPECT_TRUE(t.update(springs).retypes.empty());
}

// The springs made again from their ends and types (the overdamped step's, on lammps: what
// rank 0 deals out and the ranks' retypes keep) are the springs given, at load and after a
// change that moves some to new types, those seen from their higher end included.
TEST(SpringTypes, GiveBackTheSpringsTheyHold) {
  const auto same = [](const SpringTypes& t, const std::vector<Spring>& b) {
    if (t.size() != b.size()) return false;
    for (std::size_t s = 0; s < b.size(); ++s) {
      const auto [ea, eb] = t.ends(s);
      const Spring a = spring_of(ea, eb, t.classes()[std::size_t(t.type_of(s) - 1)]);
      if (a.a != b[s].a || a.b != b[s].b || a.rest != b[s].rest || a.k_a != b[s].k_a ||
          a.k_b != b[s].k_b)
        return false;
    }
    return true;
  };
  std::vector<Spring> springs = two_kinds();
  springs.push_back({31, 30, 1.0, 0.1, 0.5});
  SpringTypes t(springs);
  EXPECT_TRUE(same(t, springs));
  springs[1].rest = 1.5;
  springs[5].k_a = 0.9;  // seen from its higher end (21 -> 11)
  for (std::size_t s = 0; s < 3; ++s) springs[s].k_b = 0.2;
  const SpringTypesUpdate u = t.update(springs);
  EXPECT_TRUE(same(t, springs));
  ASSERT_FALSE(u.retypes.empty());
  for (const Retype& r : u.retypes)
    EXPECT_EQ(t.type_of(r.spring), r.to) << "a retype names its spring";
}

TEST(SpringTypes, MoreKindsThanDeclaredAreRefusedAndChangeNothing) {
  std::vector<Spring> springs;
  for (std::uint32_t i = 0; i < 5000; ++i) springs.push_back({i, i + 1, 1.0, 0.2, 0.2});
  SpringTypes t(springs);
  ASSERT_EQ(t.classes().size(), 4097u);  // one kind, and 4096 more
  for (std::uint32_t i = 0; i < 5000; ++i) springs[i].rest = 1.0 + 1e-4 * i;
  EXPECT_THROW(t.update(springs), ParameterError);
  for (std::size_t s = 0; s < springs.size(); ++s) ASSERT_EQ(t.type_of(s), 1);
  EXPECT_EQ(t.classes()[0].rest, 1.0);
}

}  // namespace
}  // namespace tsg::test
#endif
