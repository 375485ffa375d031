// Philox4x32-10, the counter-based generator of Salmon et al. (SC'11, "Parallel random numbers:
// as easy as 1, 2, 3"): a pure function of (counter, key), so a random number is addressed by
// (seed, node, cycle) and does not depend on thread count, backend or order of evaluation.
#pragma once

#include <cstdint>

#include "core/hd.h"

namespace tsg {

// Four words of the generator; W is std::uint32_t, or a SIMD lane type of such words
// (backends/cpu_lanes_avx512.cpp: sixteen counters at once).
template <class W>
struct Philox4Of {
  W v[4];
};
using Philox4 = Philox4Of<std::uint32_t>;

// The high and low words of a * b; lane types overload it.
TSG_HD void mulhilo(std::uint32_t a, std::uint32_t b, std::uint32_t& hi, std::uint32_t& lo) {
  const std::uint64_t p = std::uint64_t(a) * b;
  hi = std::uint32_t(p >> 32);
  lo = std::uint32_t(p);
}

template <class W>
TSG_HD Philox4Of<W> philox4x32_10(Philox4Of<W> ctr, std::uint32_t k0, std::uint32_t k1) {
  constexpr std::uint32_t M0 = 0xD2511F53u, M1 = 0xCD9E8D57u;
  constexpr std::uint32_t W0 = 0x9E3779B9u, W1 = 0xBB67AE85u;
  for (int round = 0; round < 10; ++round) {
    if (round > 0) {
      k0 += W0;
      k1 += W1;
    }
    W hi0, lo0, hi1, lo1;
    mulhilo(M0, ctr.v[0], hi0, lo0);
    mulhilo(M1, ctr.v[2], hi1, lo1);
    ctr = {{hi1 ^ ctr.v[1] ^ k0, lo1, hi0 ^ ctr.v[3] ^ k1, lo0}};
  }
  return ctr;
}

// Four random words for (seed, index, step, stream), for one index or a lane of them.
template <class W>
TSG_HD Philox4Of<W> random_words_of(std::uint64_t seed, W index, std::uint64_t step,
                                    std::uint32_t stream = 0) {
  const Philox4Of<W> counter{
      {index, W(std::uint32_t(step)), W(std::uint32_t(step >> 32)), W(stream)}};
  return philox4x32_10<W>(counter, std::uint32_t(seed), std::uint32_t(seed >> 32));
}

TSG_HD Philox4 random_words(std::uint64_t seed, std::uint32_t index, std::uint64_t step,
                            std::uint32_t stream = 0) {
  return random_words_of<std::uint32_t>(seed, index, step, stream);
}

// A word mapped to the open interval (-1, 1), symmetric about 0: mean 0, variance 1/3 (to
// 2^-48). Computed from the top 24 bits as (2k + 1 - 2^24) / 2^24, an odd integer that float
// holds exactly, so float and double backends see exactly the same value. The odd integer is
// made in unsigned words (the same bits as in signed ones), so that a lane type of words may be
// passed too, with its own signed_to_real.
template <class R>
TSG_HD R signed_to_real(std::uint32_t word) {
  return R(std::int32_t(word));
}

template <class R, class W>
TSG_HD R symmetric_unit(W word) {
  const W odd = ((word >> 8) << 1) + W(1u - (1u << 24));
  return signed_to_real<R>(odd) * R(5.9604644775390625e-08);
}

// A word mapped to the open interval (0, 1): (2k + 1) / 2^24 from the top 23 bits, exact in
// float and double alike.
template <class R>
TSG_HD R open_unit(std::uint32_t word) {
  return R(((word >> 9) << 1) + 1) * R(5.9604644775390625e-08);
}

}  // namespace tsg
