// The overdamped step's springs (backends/overdamped.cpp) summed into a batch of W networks of
// one shape at once, one lane each (block_factor.h's layout): each spring's force on its free
// ends into the right-hand side and its linearised blocks into the matrix, computed lane by lane
// with the operations of core/physics.h's spring_force and overdamped.cpp's spring block in
// their order, so that a lane's sums do not depend on its neighbours. Included by overdamped.cpp
// (for any x86-64) and overdamped_avx512.cpp (AVX-512, no fused multiply-adds, -fno-math-errno
// so that square roots are instructions); its template lives in an anonymous namespace and calls
// nothing of the standard library, so that each file keeps its own. (It does not call
// spring_force itself: an inline function of double compiled here for AVX-512 could stand in
// for the scalar code's copy at link time.)
#pragma once

#include <cstddef>
#include <cstdint>

namespace tsg {

// Where a link of the shape acts: its free ends' local rows (no_end: a fixed end) and its
// blocks' places in the batch's factor (block_factor.h); the same for every lane.
struct LinkPlace {
  static constexpr std::uint32_t no_end = 0xffffffffu;
  std::uint32_t a = no_end, b = no_end;
  std::uint32_t diagonal_a = 0, diagonal_b = 0, ab = 0, ba = 0;
};

// Per link and lane (at [link * W + lane]): the spring's ends (global node ids), rest length,
// constants and the coefficients of its blocks on its ends' rows (row factor x implicitness x
// constant; 0 for a fixed end and in a lane that holds no network).
struct LinkLanes {
  const std::uint32_t *node_a, *node_b;
  const double *rest, *k_a, *k_b, *c_a, *c_b;
};

// x: positions as 3 doubles per node (Vec3d); values null: the forces alone.
void add_springs_8_avx512(const LinkPlace* places, std::size_t links, const LinkLanes& lanes,
                          const double* x, bool symmetric, double* values, double* b);

namespace {
namespace lanes {

// A link's springs lane by lane, as one vector of lanes: its forces on its ends fa, fb from d
// (one end to the other) and, with Matrix, its block of unit constant m; coincident ends (len =
// 0) have no direction, no force and no block. (Not inlined: inlined into the link loop, GCC 12
// no longer vectorises it.)
template <int W, bool Matrix>
__attribute__((noinline)) void spring_lanes(const double (&dl)[3][W], const LinkLanes& in,
                                            std::size_t at, double (&m)[9][W], double (&fa)[3][W],
                                            double (&fb)[3][W]) {
#pragma omp simd
  for (int l = 0; l < W; ++l) {
    const double d0 = dl[0][l], d1 = dl[1][l], d2 = dl[2][l];
    const double len = __builtin_sqrt(d0 * d0 + d1 * d1 + d2 * d2);
    const bool some = len != 0;
    const double safe = some ? len : 1, rest = in.rest[at + l];
    if constexpr (Matrix) {
      const double e0 = d0 / safe, e1 = d1 / safe, e2 = d2 / safe;
      const double stretch = 1 - rest / safe, t = stretch > 0 ? stretch : 0, u = 1 - t;
      // Written out, every value computed and then chosen (the vectoriser takes no loops and
      // no branches inside this one).
      const double q0 = u * e0 * e0 + t, q1 = u * e0 * e1 + 0.0, q2 = u * e0 * e2 + 0.0,
                   q3 = u * e1 * e0 + 0.0, q4 = u * e1 * e1 + t, q5 = u * e1 * e2 + 0.0,
                   q6 = u * e2 * e0 + 0.0, q7 = u * e2 * e1 + 0.0, q8 = u * e2 * e2 + t;
      m[0][l] = some ? q0 : 0, m[1][l] = some ? q1 : 0, m[2][l] = some ? q2 : 0;
      m[3][l] = some ? q3 : 0, m[4][l] = some ? q4 : 0, m[5][l] = some ? q5 : 0;
      m[6][l] = some ? q6 : 0, m[7][l] = some ? q7 : 0, m[8][l] = some ? q8 : 0;
    }
    const double sa = in.k_a[at + l] * (len - rest) / safe;
    const double sb = in.k_b[at + l] * (len - rest) / safe;
    const double a0 = d0 * sa, a1 = d1 * sa, a2 = d2 * sa;
    const double b0 = -(d0 * sb), b1 = -(d1 * sb), b2 = -(d2 * sb);
    fa[0][l] = some ? a0 : 0, fa[1][l] = some ? a1 : 0, fa[2][l] = some ? a2 : 0;
    fb[0][l] = some ? b0 : 0, fb[1][l] = some ? b1 : 0, fb[2][l] = some ? b2 : 0;
  }
}

// A spring's block of unit constant, d from one end to the other, len = |d|: the derivative of
// the force one end feels by the other end's position, P + max(0, 1 - rest/len)(I - P), P the
// projector on the spring. The transverse term of a compressed spring (negative) is left out,
// so that the matrix stays well posed: an anchor set's free spin would otherwise become
// unstable. Its coefficient on an end's rows is c (row factor x implicitness x that end's
// constant) on the end's diagonal block and -c on its block with the other end. Matrix false:
// the forces alone (values not touched).
template <int W, bool Matrix>
void add_springs_with(const LinkPlace* places, std::size_t links, const LinkLanes& in,
                      const double* __restrict x, bool symmetric, double* __restrict values,
                      double* __restrict b) {
  constexpr std::size_t B = 9 * W, N = 3 * W;
  for (std::size_t n = 0; n < links; ++n) {
    const LinkPlace& p = places[n];
    const std::size_t at = n * W;
    double dl[3][W], m[9][W], fa[3][W], fb[3][W];
    for (int l = 0; l < W; ++l) {  // the ends' positions, gathered
      const double* xa = x + 3 * std::size_t(in.node_a[at + l]);
      const double* xb = x + 3 * std::size_t(in.node_b[at + l]);
      for (int r = 0; r < 3; ++r) dl[r][l] = xb[r] - xa[r];
    }
    spring_lanes<W, Matrix>(dl, in, at, m, fa, fb);
    const auto add = [&](std::uint32_t block, const double* c, double sign) {
      double* __restrict v = values + B * block;
#pragma GCC unroll 9
      for (int q = 0; q < 9; ++q)
#pragma omp simd
        for (int l = 0; l < W; ++l) v[q * W + l] += (sign * c[at + l]) * m[q][l];
    };
    const auto add_force = [&](std::uint32_t row, const double(&f)[3][W]) {
      double* __restrict y = b + N * row;
#pragma GCC unroll 3
      for (int r = 0; r < 3; ++r)
#pragma omp simd
        for (int l = 0; l < W; ++l) y[r * W + l] += f[r][l];
    };
    if (p.a != LinkPlace::no_end) add_force(p.a, fa);
    if (p.b != LinkPlace::no_end) add_force(p.b, fb);
    if constexpr (Matrix) {
      if (p.a != LinkPlace::no_end) add(p.diagonal_a, in.c_a, 1);
      if (p.b != LinkPlace::no_end) add(p.diagonal_b, in.c_b, 1);
      if (p.a == LinkPlace::no_end || p.b == LinkPlace::no_end) continue;
      add(p.ab, in.c_a, -1);
      if (!symmetric) add(p.ba, in.c_b, -1);
    }
  }
}

// The springs' forces into b and, where values is not null, their blocks into values.
template <int W>
void add_springs(const LinkPlace* places, std::size_t links, const LinkLanes& in, const double* x,
                 bool symmetric, double* values, double* b) {
  if (values)
    add_springs_with<W, true>(places, links, in, x, symmetric, values, b);
  else
    add_springs_with<W, false>(places, links, in, x, symmetric, values, b);
}

}  // namespace lanes
}  // namespace
}  // namespace tsg
