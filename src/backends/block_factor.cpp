#include "backends/block_factor.h"

#include "backends/block_factor_lanes.h"

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>
#include <algorithm>
#include <stdexcept>

namespace tsg {
void BlockFactor::analyse(std::uint32_t nodes,
                          const std::vector<std::pair<std::uint32_t, std::uint32_t>>& couplings,
                          bool symmetric, std::uint32_t lanes) {
  if (lanes != 1 && lanes != 8) throw std::invalid_argument("BlockFactor: 1 or 8 lanes");
  symmetric_ = symmetric;
  lanes_ = lanes;
  failed_.assign(lanes, 0);
#if defined(TSG_BLOCK_FACTOR_AVX512)
  avx512_ = lanes == 8 && __builtin_cpu_supports("avx512f");
#endif
  const auto n = nodes;
  // Minimum degree on the nodes' graph (Eigen's AMD returns the elimination order).
  std::vector<Eigen::Triplet<int>> t;
  for (std::uint32_t i = 0; i < n; ++i) t.emplace_back(i, i, 1);
  for (const auto& [a, b] : couplings) t.emplace_back(a, b, 1), t.emplace_back(b, a, 1);
  Eigen::SparseMatrix<int> pattern(n, n);
  pattern.setFromTriplets(t.begin(), t.end());
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> perm;
  Eigen::AMDOrdering<int>()(pattern, perm);
  order_.assign(perm.indices().data(), perm.indices().data() + n);
  rank_.assign(n, 0);
  for (std::uint32_t r = 0; r < n; ++r) rank_[order_[r]] = r;

  // The factor's pattern, column by column: a column's rows are its own couplings below the
  // diagonal and those of its children in the elimination tree, less the parent itself.
  std::vector<std::vector<std::uint32_t>> rows(n);
  for (const auto& [a, b] : couplings) {
    const std::uint32_t ra = rank_[a], rb = rank_[b];
    rows[std::min(ra, rb)].push_back(std::max(ra, rb));
  }
  column_begin_.assign(1, 0);
  column_row_.clear();
  for (std::uint32_t j = 0; j < n; ++j) {
    std::vector<std::uint32_t>& r = rows[j];
    std::sort(r.begin(), r.end());
    r.erase(std::unique(r.begin(), r.end()), r.end());
    if (!r.empty()) rows[r.front()].insert(rows[r.front()].end(), r.begin() + 1, r.end());
    column_row_.insert(column_row_.end(), r.begin(), r.end());
    column_begin_.push_back(std::uint32_t(column_row_.size()));
  }
  const auto lower = std::uint32_t(column_row_.size());
  lower_base_ = n;
  upper_base_ = n + lower;
  values_.assign(9 * std::size_t(lanes) * (n + (symmetric ? 1 : 2) * lower), 0.0);

  // Each elimination's targets: block (i, k) of rows i, k of column j.
  target_begin_.assign(1, 0);
  target_.clear();
  for (std::uint32_t j = 0; j < n; ++j) {
    for (std::uint32_t a = column_begin_[j]; a < column_begin_[j + 1]; ++a)
      for (std::uint32_t b = column_begin_[j]; b < column_begin_[j + 1]; ++b) {
        if (symmetric && b > a) break;
        target_.push_back(placed(column_row_[a], column_row_[b]));
      }
    target_begin_.push_back(std::uint32_t(target_.size()));
  }
  std::uint32_t widest = 0;
  for (std::uint32_t j = 0; j < n; ++j)
    widest = std::max(widest, column_begin_[j + 1] - column_begin_[j]);
  scratch_.assign(9 * std::size_t(lanes) * widest, 0.0);
}

std::uint32_t BlockFactor::placed(std::uint32_t ri, std::uint32_t rj) const {
  if (ri == rj) return ri;
  const std::uint32_t col = std::min(ri, rj), row = std::max(ri, rj);
  const auto first = column_row_.begin() + column_begin_[col];
  const auto last = column_row_.begin() + column_begin_[col + 1];
  const auto at = std::uint32_t(std::lower_bound(first, last, row) - column_row_.begin());
  return (ri > rj || symmetric_ ? lower_base_ : upper_base_) + at;
}

std::uint32_t BlockFactor::block(std::uint32_t i, std::uint32_t j) const {
  return placed(rank_[i], rank_[j]);
}

void BlockFactor::zero() { std::fill(values_.begin(), values_.end(), 0.0); }

FactorShape BlockFactor::shape() const {
  FactorShape s;
  s.nodes = std::uint32_t(rank_.size());
  s.symmetric = symmetric_;
  s.column_begin = column_begin_.data();
  s.column_row = column_row_.data();
  s.target_begin = target_begin_.data();
  s.target = target_.data();
  s.lower_base = lower_base_;
  s.upper_base = upper_base_;
  return s;
}

bool BlockFactor::factorize() {
  std::fill(failed_.begin(), failed_.end(), 0);
  const FactorShape s = shape();
  if (lanes_ == 1)
    lanes::factorize<1>(s, values_.data(), scratch_.data(), failed_.data());
  else if (avx512_)
    factorize_8_avx512(s, values_.data(), scratch_.data(), failed_.data());
  else
    lanes::factorize<8>(s, values_.data(), scratch_.data(), failed_.data());
  return std::find(failed_.begin(), failed_.end(), 1) == failed_.end();
}

// The right-hand side into the elimination order, solved there, and back.
void BlockFactor::solve(std::vector<double>& b) {
  const auto n = std::uint32_t(rank_.size());
  const std::size_t N = 3 * std::size_t(lanes_);
  work_.resize(N * n);
  double* y = work_.data();
  for (std::uint32_t r = 0; r < n; ++r) std::copy_n(b.data() + N * order_[r], N, y + N * r);
  const FactorShape s = shape();
  if (lanes_ == 1)
    lanes::solve<1>(s, values_.data(), y);
  else if (avx512_)
    solve_8_avx512(s, values_.data(), y);
  else
    lanes::solve<8>(s, values_.data(), y);
  for (std::uint32_t r = 0; r < n; ++r) std::copy_n(y + N * r, N, b.data() + N * order_[r]);
}

}  // namespace tsg
