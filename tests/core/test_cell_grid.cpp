// Grid contacts equal brute-force contacts on random polydisperse sets.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <set>
#include <utility>
#include <vector>

#include "core/cell_grid.h"
#include "core/philox.h"

namespace tsg {
namespace {

using Pairs = std::set<std::pair<std::uint32_t, std::uint32_t>>;

template <class R>
Pairs brute_force(const std::vector<Vec3<R>>& x, const std::vector<R>& r) {
  Pairs p;
  for (std::uint32_t i = 0; i < x.size(); ++i)
    for (std::uint32_t j = i + 1; j < x.size(); ++j) {
      const Vec3<R> d = x[i] - x[j];
      const R touch = r[i] + r[j];
      if (dot(d, d) < touch * touch) p.insert({i, j});
    }
  return p;
}

template <class R>
Pairs with_grid(const std::vector<Vec3<R>>& x, const std::vector<R>& r, std::uint64_t max_cells) {
  Vec3<R> lo = x[0], hi = x[0];
  for (const Vec3<R>& p : x) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  const R cell = R(2) * *std::max_element(r.begin(), r.end()) * R(1.0001);
  const GridGeometry<R> g = make_grid_geometry(lo, hi, cell, max_cells);
  std::vector<std::uint32_t> cell_of(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) cell_of[i] = g.cell_of(x[i]);
  CellList cells;
  sort_into_cells(cell_of, g.cell_count(), cells);
  Pairs p;
  for (std::uint32_t i = 0; i < x.size(); ++i) {
    std::int32_t c[3];
    g.coords(x[i], c);
    for_each_neighbour_range(g, cells.start.data(), c,
                             [&](std::uint32_t first, std::uint32_t last) {
                               for (std::uint32_t s = first; s < last; ++s) {
                                 const std::uint32_t j = cells.member[s];
                                 const Vec3<R> d = x[i] - x[j];
                                 const R touch = r[i] + r[j];
                                 if (j != i && dot(d, d) < touch * touch)
                                   p.insert({std::min(i, j), std::max(i, j)});
                               }
                             });
  }
  return p;
}

// Radii 0.1 .. 0.8; most points uniform in a box, some exactly on cell borders (multiples of
// the cell edge), some far outside it.
template <class R>
void check(std::uint64_t seed, std::uint64_t max_cells) {
  std::vector<Vec3<R>> x;
  std::vector<R> r;
  const int n = 1500;
  for (int i = 0; i < n; ++i) {
    const Philox4 w = random_words(seed, std::uint32_t(i), 0);
    const R radius = R(0.1) + R(0.7) * open_unit<R>(w.v[3]);
    Vec3<R> p{R(12) * open_unit<R>(w.v[0]), R(12) * open_unit<R>(w.v[1]),
              R(12) * open_unit<R>(w.v[2])};
    if (i % 10 == 0) p = {std::floor(p.x), std::floor(p.y * R(0.625)) * R(1.6), p.z};
    if (i % 97 == 0) p = p * R(40) - Vec3<R>{R(300), R(100), R(-50)};
    x.push_back(p);
    r.push_back(radius);
  }
  const Pairs expected = brute_force(x, r);
  ASSERT_GT(expected.size(), 500u);
  EXPECT_EQ(with_grid(x, r, max_cells), expected) << "seed " << seed << " cells " << max_cells;
}

TEST(CellGrid, MatchesBruteForceInDouble) {
  for (std::uint64_t seed : {1, 2, 3}) check<double>(seed, 3000);
}

TEST(CellGrid, MatchesBruteForceInFloat) {
  for (std::uint64_t seed : {4, 5}) check<float>(seed, 3000);
}

TEST(CellGrid, MatchesBruteForceWhenCellsAliasHeavily) {
  check<double>(6, 27);  // a 3x3x3 grid: everything wraps
  check<float>(7, 100);
}

TEST(CellGrid, CountingSortIsStable) {
  const std::vector<std::uint32_t> cell_of{2, 0, 2, 1, 0, 2};
  CellList c;
  sort_into_cells(cell_of, 4, c);
  EXPECT_EQ(c.start, (std::vector<std::uint32_t>{0, 2, 3, 6, 6}));
  EXPECT_EQ(c.member, (std::vector<std::uint32_t>{1, 4, 3, 0, 2, 5}));
}

// With one member per cell, the ranges around any cell (inside, on a face, in a corner where
// rows wrap) hold exactly its 27 neighbour cells, each once.
TEST(CellGrid, NeighbourRangesCoverTheTwentySevenCellsOnce) {
  GridGeometry<double> g;
  g.dims[0] = 5, g.dims[1] = 4, g.dims[2] = 3;
  std::vector<std::uint32_t> cell_of(g.cell_count());
  for (std::uint32_t c = 0; c < cell_of.size(); ++c) cell_of[c] = c;
  CellList cells;
  sort_into_cells(cell_of, g.cell_count(), cells);
  for (const auto& at : {std::array<std::int32_t, 3>{2, 1, 1}, {0, 0, 0}, {4, 3, 2}, {1, 2, 0}}) {
    std::multiset<std::uint32_t> seen;
    for_each_neighbour_range(g, cells.start.data(), at.data(),
                             [&](std::uint32_t a, std::uint32_t b) {
                               for (std::uint32_t s = a; s < b; ++s) seen.insert(cells.member[s]);
                             });
    std::multiset<std::uint32_t> expected;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          expected.insert(
              g.index((at[0] + dx + 5) % 5, (at[1] + dy + 4) % 4, (at[2] + dz + 3) % 3));
    EXPECT_EQ(seen, expected) << at[0] << "," << at[1] << "," << at[2];
  }
}

}  // namespace
}  // namespace tsg
