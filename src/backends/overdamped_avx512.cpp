// The overdamped step's springs on eight lanes (overdamped_lanes.h), compiled alone with
// -mavx512f, -ffp-contract=off and -fno-math-errno (src/CMakeLists.txt): eight doubles a vector,
// each lane rounding as the one-lane code does. Only called where the processor has AVX-512
// (overdamped.cpp asks).
#include "backends/overdamped_lanes.h"

namespace tsg {

void add_springs_8_avx512(const LinkPlace* places, std::size_t links, const LinkLanes& lanes,
                          const double* x, bool symmetric, double* values, double* b) {
  lanes::add_springs<8>(places, links, lanes, x, symmetric, values, b);
}

}  // namespace tsg
