// The block factorisation's elimination and solve (backends/block_factor.h) on W lanes: W
// matrices of one pattern at once, entry q of block b of lane l at values[(9 b + q) W + l],
// each lane computed with the operations of the one-lane code in its order, so that a lane's
// result does not depend on its neighbours (nor on W). Included by block_factor.cpp (for any
// x86-64) and block_factor_avx512.cpp (AVX-512, without fused multiply-adds); its templates
// live in an anonymous namespace and call nothing of the standard library, so that each file
// keeps its own and no AVX-512 code can stand in for another file's. The 3x3 kernels take
// restrict pointers (their blocks never overlap: a target lies in a later column than its
// operands) and unroll their loops, so that each operand is loaded once: without that GCC
// reloaded them after every store and the step took 1.7 times as long (docs/performance.md).
#pragma once

#include <cstddef>
#include <cstdint>

namespace tsg {

// What the kernels read of a factor's analysis (block_factor.h).
struct FactorShape {
  std::uint32_t nodes = 0;
  bool symmetric = true;
  const std::uint32_t* column_begin = nullptr;  // nodes + 1
  const std::uint32_t* column_row = nullptr;
  const std::uint32_t* target_begin = nullptr;  // nodes + 1
  const std::uint32_t* target = nullptr;
  std::uint32_t lower_base = 0, upper_base = 0;
};

// The kernels on eight lanes with AVX-512 (block_factor_avx512.cpp; only where the processor
// has it). `failed[l]` is set for a lane whose diagonal block became singular or not finite.
void factorize_8_avx512(const FactorShape& s, double* values, double* scratch,
                        std::uint8_t* failed);
void solve_8_avx512(const FactorShape& s, const double* values, double* y);

namespace {
namespace lanes {

// m <- m - a b (3x3, row major), lane by lane.
template <int W>
inline void subtract_product(double* __restrict m, const double* __restrict a,
                             const double* __restrict b) {
#pragma GCC unroll 3
  for (int r = 0; r < 3; ++r)
#pragma GCC unroll 3
    for (int c = 0; c < 3; ++c)
      for (int l = 0; l < W; ++l)
        m[(3 * r + c) * W + l] -= a[(3 * r) * W + l] * b[c * W + l] +
                                  a[(3 * r + 1) * W + l] * b[(3 + c) * W + l] +
                                  a[(3 * r + 2) * W + l] * b[(6 + c) * W + l];
}

// m <- m - a b^T.
template <int W>
inline void subtract_product_transposed(double* __restrict m, const double* __restrict a,
                                        const double* __restrict b) {
#pragma GCC unroll 3
  for (int r = 0; r < 3; ++r)
#pragma GCC unroll 3
    for (int c = 0; c < 3; ++c)
      for (int l = 0; l < W; ++l)
        m[(3 * r + c) * W + l] -= a[(3 * r) * W + l] * b[(3 * c) * W + l] +
                                  a[(3 * r + 1) * W + l] * b[(3 * c + 1) * W + l] +
                                  a[(3 * r + 2) * W + l] * b[(3 * c + 2) * W + l];
}

// out <- a b.
template <int W>
inline void product(double* __restrict out, const double* __restrict a,
                    const double* __restrict b) {
#pragma GCC unroll 3
  for (int r = 0; r < 3; ++r)
#pragma GCC unroll 3
    for (int c = 0; c < 3; ++c)
      for (int l = 0; l < W; ++l)
        out[(3 * r + c) * W + l] = a[(3 * r) * W + l] * b[c * W + l] +
                                   a[(3 * r + 1) * W + l] * b[(3 + c) * W + l] +
                                   a[(3 * r + 2) * W + l] * b[(6 + c) * W + l];
}

// Inverts m in place by its adjugate, lane by lane; a lane that is singular or not finite is
// marked in `failed` (and left with non-finite values).
template <int W>
inline void invert(double* m, std::uint8_t* failed) {
  for (int l = 0; l < W; ++l) {
    const auto e = [&](int q) { return m[q * W + l]; };
    const double c00 = e(4) * e(8) - e(5) * e(7), c01 = e(5) * e(6) - e(3) * e(8),
                 c02 = e(3) * e(7) - e(4) * e(6);
    const double det = e(0) * c00 + e(1) * c01 + e(2) * c02;
    if (!(det - det == 0 && det != 0)) failed[l] = 1;  // det - det: NaN unless finite
    const double s = 1 / det;
    const double inv[9] = {
        c00 * s, (e(2) * e(7) - e(1) * e(8)) * s, (e(1) * e(5) - e(2) * e(4)) * s,
        c01 * s, (e(0) * e(8) - e(2) * e(6)) * s, (e(2) * e(3) - e(0) * e(5)) * s,
        c02 * s, (e(1) * e(6) - e(0) * e(7)) * s, (e(0) * e(4) - e(1) * e(3)) * s};
    for (int q = 0; q < 9; ++q) m[q * W + l] = inv[q];
  }
}

template <int W>
inline void copy_blocks(double* to, const double* from, std::uint32_t blocks) {
  for (std::uint32_t k = 0; k < 9 * W * blocks; ++k) to[k] = from[k];
}

template <int W>
void factorize(const FactorShape& s, double* v, double* scratch, std::uint8_t* failed) {
  constexpr std::size_t B = 9 * W;  // doubles per block
  for (std::uint32_t j = 0; j < s.nodes; ++j) {
    double* d = v + B * j;
    invert<W>(d, failed);
    const std::uint32_t first = s.column_begin[j], count = s.column_begin[j + 1] - first;
    double* lower = v + B * (s.lower_base + first);
    double* upper = v + B * (s.upper_base + first);
    // L_ij = A_ij D^-1 into scratch; the update A_ik -= L_ij U_jk, U_jk = A_kj^T where
    // symmetric (the lower blocks not yet overwritten), else the stored upper block.
    double* l = scratch;
    for (std::uint32_t a = 0; a < count; ++a) product<W>(l + B * a, lower + B * a, d);
    const std::uint32_t* target = s.target + s.target_begin[j];
    for (std::uint32_t a = 0; a < count; ++a) {
      if (s.symmetric) {
        for (std::uint32_t b = 0; b <= a; ++b)
          subtract_product_transposed<W>(v + B * *target++, l + B * a, lower + B * b);
      } else {
        for (std::uint32_t b = 0; b < count; ++b)
          subtract_product<W>(v + B * *target++, l + B * a, upper + B * b);
      }
    }
    copy_blocks<W>(lower, l, count);
    if (!s.symmetric)
      for (std::uint32_t b = 0; b < count; ++b) {
        double u[B];
        product<W>(u, d, upper + B * b);
        copy_blocks<W>(upper + B * b, u, 1);
      }
  }
}

// y <- y - m x (3-vectors, lane by lane); transposed: y <- y - m^T x.
template <int W>
inline void subtract_apply(double* __restrict y, const double* __restrict m,
                           const double* __restrict x) {
#pragma GCC unroll 3
  for (int r = 0; r < 3; ++r)
    for (int l = 0; l < W; ++l)
      y[r * W + l] -= m[(3 * r) * W + l] * x[l] + m[(3 * r + 1) * W + l] * x[W + l] +
                      m[(3 * r + 2) * W + l] * x[2 * W + l];
}
template <int W>
inline void subtract_apply_transposed(double* __restrict y, const double* __restrict m,
                                      const double* __restrict x) {
#pragma GCC unroll 3
  for (int r = 0; r < 3; ++r)
    for (int l = 0; l < W; ++l)
      y[r * W + l] -= m[r * W + l] * x[l] + m[(3 + r) * W + l] * x[W + l] +
                      m[(6 + r) * W + l] * x[2 * W + l];
}

// Solves in place: y holds 3 doubles per node and lane, nodes in the elimination order
// (entry r of node position p of lane l at y[(3 p + r) W + l]).
template <int W>
void solve(const FactorShape& s, const double* v, double* y) {
  constexpr std::size_t B = 9 * W, N = 3 * W;
  const double* lower = v + B * s.lower_base;
  const double* upper = v + B * s.upper_base;
  for (std::uint32_t j = 0; j < s.nodes; ++j)  // L z = b
    for (std::uint32_t a = s.column_begin[j]; a < s.column_begin[j + 1]; ++a)
      subtract_apply<W>(y + N * s.column_row[a], lower + B * a, y + N * j);
  for (std::uint32_t j = 0; j < s.nodes; ++j) {  // D w = z
    double w[N];
    for (std::size_t k = 0; k < N; ++k) w[k] = y[N * j + k];
    const double* d = v + B * j;
    for (int r = 0; r < 3; ++r)
      for (int l = 0; l < W; ++l)
        y[N * j + r * W + l] = d[(3 * r) * W + l] * w[l] + d[(3 * r + 1) * W + l] * w[W + l] +
                               d[(3 * r + 2) * W + l] * w[2 * W + l];
  }
  for (std::uint32_t j = s.nodes; j-- > 0;)  // U x = w
    for (std::uint32_t a = s.column_begin[j]; a < s.column_begin[j + 1]; ++a) {
      const double* yk = y + N * s.column_row[a];
      if (s.symmetric)
        subtract_apply_transposed<W>(y + N * j, lower + B * a, yk);
      else
        subtract_apply<W>(y + N * j, upper + B * a, yk);
    }
}

}  // namespace lanes
}  // namespace
}  // namespace tsg
