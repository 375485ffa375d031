// The overdamped step's block factorisation (backends/block_factor.h) against Eigen's dense LU
// on random block matrices with the overdamped step's structure: a diagonal made of a drag
// (or nothing) plus the springs' blocks, couplings the springs' negative blocks.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "backends/block_factor.h"

namespace tsg {
namespace {

struct Case {
  std::uint32_t nodes;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> couplings;
  Eigen::MatrixXd dense;
};

// A chain with random chords (fill-in beyond the pattern), every coupling a spring's block
// -k (e e^T + t I) with its sum on both diagonals (as the overdamped step's K), a drag on every
// other node; `symmetric` false gives each end its own constant (the forces have no energy).
// `values_seed` > 0: the values drawn from it, on the pattern of `seed`.
Case springs_case(std::uint32_t nodes, bool symmetric, std::uint32_t seed,
                  std::uint32_t values_seed = 0) {
  std::mt19937 pattern_rng(seed), values_rng(values_seed);
  std::mt19937& rng = pattern_rng;
  std::uniform_real_distribution<double> u(-1, 1), k(0.5, 2);
  Case c{nodes, {}, Eigen::MatrixXd::Zero(3 * nodes, 3 * nodes)};
  for (std::uint32_t i = 0; i + 1 < nodes; ++i) c.couplings.emplace_back(i, i + 1);
  for (std::uint32_t n = 0; n < nodes; ++n) {
    const std::uint32_t a = rng() % nodes, b = rng() % nodes;
    if (a != b) c.couplings.emplace_back(a, b);
  }
  std::mt19937& vr = values_seed > 0 ? values_rng : pattern_rng;
  for (const auto& [a, b] : c.couplings) {
    Eigen::Vector3d e(u(vr), u(vr), u(vr));
    e.normalize();
    const Eigen::Matrix3d m = e * e.transpose() + 0.1 * Eigen::Matrix3d::Identity();
    const double ka = k(vr), kb = symmetric ? ka : k(vr);
    c.dense.block<3, 3>(3 * a, 3 * a) += ka * m;
    c.dense.block<3, 3>(3 * b, 3 * b) += kb * m;
    c.dense.block<3, 3>(3 * a, 3 * b) -= ka * m;
    c.dense.block<3, 3>(3 * b, 3 * a) -= kb * m;
  }
  for (std::uint32_t i = 0; i < nodes; i += 2)
    c.dense.block<3, 3>(3 * i, 3 * i).diagonal().array() += 3;
  return c;
}

// The case's blocks into the factor's places (each once: a symmetric factor keeps one of a
// pair), in lane `lane`.
void assemble(BlockFactor& f, const Case& c, std::uint32_t lane = 0) {
  if (lane == 0) f.zero();
  const std::uint32_t W = f.lanes();
  for (std::uint32_t i = 0; i < c.nodes; ++i)
    for (std::uint32_t j = 0; j < c.nodes; ++j) {
      const bool coupled = i == j ||
                           std::any_of(c.couplings.begin(), c.couplings.end(), [&](auto p) {
                             return (p.first == i && p.second == j) ||
                                    (p.first == j && p.second == i);
                           });
      if (!coupled || !f.stored(i, j)) continue;
      double* v = f.values() + 9 * std::size_t(W) * f.block(i, j) + lane;
      for (int r = 0; r < 3; ++r)
        for (int q = 0; q < 3; ++q) v[(3 * r + q) * W] = c.dense(3 * i + r, 3 * j + q);
    }
}

void expect_solves(bool symmetric) {
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    const Case c = springs_case(40, symmetric, seed);
    BlockFactor f;
    f.analyse(c.nodes, c.couplings, symmetric);
    for (int round = 0; round < 2; ++round) {  // the same pattern factorised again
      assemble(f, c);
      ASSERT_TRUE(f.factorize());
      Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(3 * c.nodes, -1, 2 + round);
      std::vector<double> x(b.data(), b.data() + b.size());
      f.solve(x);
      const Eigen::VectorXd expected = c.dense.fullPivLu().solve(b);
      // Double precision on a matrix of condition ~1e3: 1e-10 of the solution's size.
      EXPECT_LT((Eigen::Map<Eigen::VectorXd>(x.data(), b.size()) - expected).norm(),
                1e-10 * expected.norm())
          << "seed " << seed;
    }
  }
}

TEST(BlockFactor, SolvesSymmetricSpringMatrices) { expect_solves(true); }

TEST(BlockFactor, SolvesUnsymmetricSpringMatrices) { expect_solves(false); }

TEST(BlockFactor, SaysWhenADiagonalBlockIsSingular) {
  // Two free nodes joined by one spring along x and no drag: nothing holds y and z.
  Case c{2, {{0, 1}}, Eigen::MatrixXd::Zero(6, 6)};
  BlockFactor f;
  f.analyse(2, c.couplings, true);
  f.zero();
  f.values()[9 * f.block(0, 0)] = 1;
  f.values()[9 * f.block(1, 1)] = 1;
  EXPECT_FALSE(f.factorize());
}

// Eight lanes (eight matrices of one pattern at once, on AVX-512 where the processor has it)
// against each matrix factorised and solved alone: bit for bit, as every lane does the one-lane
// code's operations in its order. And a lane that is singular is told apart from the others,
// which are solved all the same.
void expect_lanes_equal_one_lane(bool symmetric) {
  constexpr std::uint32_t W = 8, nodes = 40;
  BlockFactor lanes;
  std::vector<double> b(3 * nodes * W);
  std::vector<std::vector<double>> alone;
  for (std::uint32_t l = 0; l < W; ++l) {
    const Case c = springs_case(nodes, symmetric, 1, 100 + l);  // one pattern, eight matrices
    if (l == 0) lanes.analyse(nodes, c.couplings, symmetric, W);
    assemble(lanes, c, l);
    BlockFactor one;
    one.analyse(nodes, c.couplings, symmetric);
    assemble(one, c);
    std::vector<double> x(3 * nodes);
    for (std::size_t k = 0; k < x.size(); ++k) x[k] = b[k * W + l] = std::sin(double(k + 7 * l));
    ASSERT_TRUE(one.factorize());
    one.solve(x);
    alone.push_back(x);
  }
  // Lane 3 with a block that is not finite (its factorisation fails wherever it comes in the
  // elimination; the other lanes must not see it).
  for (int q = 0; q < 9; ++q)
    lanes.values()[(9 * std::size_t(lanes.block(5, 5)) + q) * W + 3] = std::nan("");
  EXPECT_FALSE(lanes.factorize());
  for (std::uint32_t l = 0; l < W; ++l) EXPECT_EQ(lanes.failed(l), l == 3) << "lane " << l;
  lanes.solve(b);
  for (std::uint32_t l = 0; l < W; ++l) {
    if (l == 3) continue;
    for (std::size_t k = 0; k < 3 * nodes; ++k)
      ASSERT_EQ(b[k * W + l], alone[l][k]) << "lane " << l << ", entry " << k;
  }
}

TEST(BlockFactor, EightLanesGiveWhatEachGivesAloneSymmetric) { expect_lanes_equal_one_lane(true); }

TEST(BlockFactor, EightLanesGiveWhatEachGivesAloneUnsymmetric) {
  expect_lanes_equal_one_lane(false);
}

}  // namespace
}  // namespace tsg
