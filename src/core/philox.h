// Philox4x32-10, the counter-based generator of Salmon et al. (SC'11, "Parallel random numbers:
// as easy as 1, 2, 3"): a pure function of (counter, key), so a random number is addressed by
// (seed, node, cycle) and does not depend on thread count, backend or order of evaluation.
#pragma once

#include <cstdint>

#include "core/hd.h"

namespace tsg {

struct Philox4 {
  std::uint32_t v[4];
};

TSG_HD Philox4 philox4x32_10(Philox4 ctr, std::uint32_t k0, std::uint32_t k1) {
  constexpr std::uint32_t M0 = 0xD2511F53u, M1 = 0xCD9E8D57u;
  constexpr std::uint32_t W0 = 0x9E3779B9u, W1 = 0xBB67AE85u;
  for (int round = 0; round < 10; ++round) {
    if (round > 0) {
      k0 += W0;
      k1 += W1;
    }
    const std::uint64_t p0 = std::uint64_t(M0) * ctr.v[0];
    const std::uint64_t p1 = std::uint64_t(M1) * ctr.v[2];
    ctr = {{std::uint32_t(p1 >> 32) ^ ctr.v[1] ^ k0, std::uint32_t(p1),
            std::uint32_t(p0 >> 32) ^ ctr.v[3] ^ k1, std::uint32_t(p0)}};
  }
  return ctr;
}

// Four random words for (seed, index, step, stream).
TSG_HD Philox4 random_words(std::uint64_t seed, std::uint32_t index, std::uint64_t step,
                            std::uint32_t stream = 0) {
  return philox4x32_10({{index, std::uint32_t(step), std::uint32_t(step >> 32), stream}},
                       std::uint32_t(seed), std::uint32_t(seed >> 32));
}

// A word mapped to the open interval (-1, 1), symmetric about 0: mean 0, variance 1/3 (to
// 2^-48). Computed from the top 24 bits as (2k + 1 - 2^24) / 2^24, an odd integer that float
// holds exactly, so float and double backends see exactly the same value.
template <class R>
TSG_HD R symmetric_unit(std::uint32_t word) {
  const std::int32_t odd = std::int32_t((word >> 8) << 1) + 1 - (1 << 24);
  return R(odd) * R(5.9604644775390625e-08);
}

// A word mapped to the open interval (0, 1): (2k + 1) / 2^24 from the top 23 bits, exact in
// float and double alike.
template <class R>
TSG_HD R open_unit(std::uint32_t word) {
  return R(((word >> 9) << 1) + 1) * R(5.9604644775390625e-08);
}

}  // namespace tsg
