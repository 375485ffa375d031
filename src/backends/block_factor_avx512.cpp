// The block factorisation's kernels on eight lanes (block_factor_lanes.h), compiled alone with
// -mavx512f and -ffp-contract=off (src/CMakeLists.txt): eight doubles a vector, each lane
// rounding as the one-lane code does. Only called where the processor has AVX-512
// (block_factor.cpp asks).
#include "backends/block_factor_lanes.h"

namespace tsg {

void factorize_8_avx512(const FactorShape& s, double* values, double* scratch,
                        std::uint8_t* failed) {
  lanes::factorize<8>(s, values, scratch, failed);
}

void solve_8_avx512(const FactorShape& s, const double* values, double* y) {
  lanes::solve<8>(s, values, y);
}

}  // namespace tsg
