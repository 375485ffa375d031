// The overdamped step's block factorisation (backends/block_factor.h) against Eigen's dense LU
// on random block matrices with the overdamped step's structure: a diagonal made of a drag
// (or nothing) plus the springs' blocks, couplings the springs' negative blocks.
#include <gtest/gtest.h>

#include <Eigen/Dense>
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
Case springs_case(std::uint32_t nodes, bool symmetric, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1), k(0.5, 2);
  Case c{nodes, {}, Eigen::MatrixXd::Zero(3 * nodes, 3 * nodes)};
  for (std::uint32_t i = 0; i + 1 < nodes; ++i) c.couplings.emplace_back(i, i + 1);
  for (std::uint32_t n = 0; n < nodes; ++n) {
    const std::uint32_t a = rng() % nodes, b = rng() % nodes;
    if (a != b) c.couplings.emplace_back(a, b);
  }
  for (const auto& [a, b] : c.couplings) {
    Eigen::Vector3d e(u(rng), u(rng), u(rng));
    e.normalize();
    const Eigen::Matrix3d m = e * e.transpose() + 0.1 * Eigen::Matrix3d::Identity();
    const double ka = k(rng), kb = symmetric ? ka : k(rng);
    c.dense.block<3, 3>(3 * a, 3 * a) += ka * m;
    c.dense.block<3, 3>(3 * b, 3 * b) += kb * m;
    c.dense.block<3, 3>(3 * a, 3 * b) -= ka * m;
    c.dense.block<3, 3>(3 * b, 3 * a) -= kb * m;
  }
  for (std::uint32_t i = 0; i < nodes; i += 2)
    c.dense.block<3, 3>(3 * i, 3 * i).diagonal().array() += 3;
  return c;
}

// The case's blocks into the factor's places (each once: a symmetric factor keeps one of a pair).
void assemble(BlockFactor& f, const Case& c) {
  f.zero();
  for (std::uint32_t i = 0; i < c.nodes; ++i)
    for (std::uint32_t j = 0; j < c.nodes; ++j) {
      const bool coupled = i == j ||
                           std::any_of(c.couplings.begin(), c.couplings.end(), [&](auto p) {
                             return (p.first == i && p.second == j) ||
                                    (p.first == j && p.second == i);
                           });
      if (!coupled || !f.stored(i, j)) continue;
      double* v = f.values() + 9 * std::size_t(f.block(i, j));
      for (int r = 0; r < 3; ++r)
        for (int q = 0; q < 3; ++q) v[3 * r + q] = c.dense(3 * i + r, 3 * j + q);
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

}  // namespace
}  // namespace tsg
