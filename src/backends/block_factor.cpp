#include "backends/block_factor.h"

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>

namespace tsg {
namespace {

// m <- m - a b (3x3, row major).
inline void subtract_product(double* m, const double* a, const double* b) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      m[3 * r + c] -= a[3 * r] * b[c] + a[3 * r + 1] * b[3 + c] + a[3 * r + 2] * b[6 + c];
}

// m <- m - a b^T.
inline void subtract_product_transposed(double* m, const double* a, const double* b) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      m[3 * r + c] -= a[3 * r] * b[3 * c] + a[3 * r + 1] * b[3 * c + 1] +
                      a[3 * r + 2] * b[3 * c + 2];
}

// out <- a b.
inline void product(double* out, const double* a, const double* b) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      out[3 * r + c] = a[3 * r] * b[c] + a[3 * r + 1] * b[3 + c] + a[3 * r + 2] * b[6 + c];
}

// Inverts m in place by its adjugate; false if it is singular or not finite.
bool invert(double* m) {
  const double c00 = m[4] * m[8] - m[5] * m[7], c01 = m[5] * m[6] - m[3] * m[8],
               c02 = m[3] * m[7] - m[4] * m[6];
  const double det = m[0] * c00 + m[1] * c01 + m[2] * c02;
  if (!(std::isfinite(det) && det != 0)) return false;
  const double s = 1 / det;
  const double inv[9] = {c00 * s, (m[2] * m[7] - m[1] * m[8]) * s, (m[1] * m[5] - m[2] * m[4]) * s,
                         c01 * s, (m[0] * m[8] - m[2] * m[6]) * s, (m[2] * m[3] - m[0] * m[5]) * s,
                         c02 * s, (m[1] * m[6] - m[0] * m[7]) * s, (m[0] * m[4] - m[1] * m[3]) * s};
  std::copy(inv, inv + 9, m);
  return true;
}

// y <- y - m x (3-vectors); transposed: y <- y - m^T x.
inline void subtract_apply(double* y, const double* m, const double* x) {
  for (int r = 0; r < 3; ++r) y[r] -= m[3 * r] * x[0] + m[3 * r + 1] * x[1] + m[3 * r + 2] * x[2];
}
inline void subtract_apply_transposed(double* y, const double* m, const double* x) {
  for (int r = 0; r < 3; ++r) y[r] -= m[r] * x[0] + m[3 + r] * x[1] + m[6 + r] * x[2];
}

}  // namespace

void BlockFactor::analyse(std::uint32_t nodes,
                          const std::vector<std::pair<std::uint32_t, std::uint32_t>>& couplings,
                          bool symmetric) {
  symmetric_ = symmetric;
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
  values_.assign(9 * std::size_t(n + (symmetric ? 1 : 2) * lower), 0.0);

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
  scratch_.assign(9 * std::size_t(widest), 0.0);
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

bool BlockFactor::factorize() {
  const auto n = std::uint32_t(rank_.size());
  double* v = values_.data();
  for (std::uint32_t j = 0; j < n; ++j) {
    double* d = v + 9 * std::size_t(j);
    if (!invert(d)) return false;
    const std::uint32_t first = column_begin_[j], count = column_begin_[j + 1] - first;
    double* lower = v + 9 * std::size_t(lower_base_ + first);
    double* upper = v + 9 * std::size_t(upper_base_ + first);
    // L_ij = A_ij D^-1 into scratch; the update A_ik -= L_ij U_jk, U_jk = A_kj^T where
    // symmetric (the lower blocks not yet overwritten), else the stored upper block.
    double* l = scratch_.data();
    for (std::uint32_t a = 0; a < count; ++a) product(l + 9 * a, lower + 9 * a, d);
    const std::uint32_t* target = target_.data() + target_begin_[j];
    for (std::uint32_t a = 0; a < count; ++a) {
      if (symmetric_) {
        for (std::uint32_t b = 0; b <= a; ++b)
          subtract_product_transposed(v + 9 * std::size_t(*target++), l + 9 * a, lower + 9 * b);
      } else {
        for (std::uint32_t b = 0; b < count; ++b)
          subtract_product(v + 9 * std::size_t(*target++), l + 9 * a, upper + 9 * b);
      }
    }
    std::copy(l, l + 9 * std::size_t(count), lower);
    if (!symmetric_)
      for (std::uint32_t b = 0; b < count; ++b) {
        double u[9];
        product(u, d, upper + 9 * b);
        std::copy(u, u + 9, upper + 9 * b);
      }
  }
  return true;
}

void BlockFactor::solve(std::vector<double>& b) {
  const auto n = std::uint32_t(rank_.size());
  const double* v = values_.data();
  const double* lower = v + 9 * std::size_t(lower_base_);
  const double* upper = v + 9 * std::size_t(upper_base_);
  work_.resize(3 * std::size_t(n));
  double* y = work_.data();
  for (std::uint32_t r = 0; r < n; ++r)
    std::copy_n(b.data() + 3 * std::size_t(order_[r]), 3, y + 3 * r);
  for (std::uint32_t j = 0; j < n; ++j)  // L z = b
    for (std::uint32_t a = column_begin_[j]; a < column_begin_[j + 1]; ++a)
      subtract_apply(y + 3 * column_row_[a], lower + 9 * std::size_t(a), y + 3 * j);
  for (std::uint32_t j = 0; j < n; ++j) {  // D w = z
    double w[3] = {y[3 * j], y[3 * j + 1], y[3 * j + 2]};
    const double* d = v + 9 * std::size_t(j);
    for (int r = 0; r < 3; ++r)
      y[3 * j + r] = d[3 * r] * w[0] + d[3 * r + 1] * w[1] + d[3 * r + 2] * w[2];
  }
  for (std::uint32_t j = n; j-- > 0;)  // U x = w
    for (std::uint32_t a = column_begin_[j]; a < column_begin_[j + 1]; ++a) {
      const double* yk = y + 3 * column_row_[a];
      if (symmetric_)
        subtract_apply_transposed(y + 3 * j, lower + 9 * std::size_t(a), yk);
      else
        subtract_apply(y + 3 * j, upper + 9 * std::size_t(a), yk);
    }
  for (std::uint32_t r = 0; r < n; ++r)
    std::copy_n(y + 3 * r, 3, b.data() + 3 * std::size_t(order_[r]));
}

}  // namespace tsg
