#include "backends/cpu_lanes.h"

#include <algorithm>
#include <stdexcept>

namespace tsg {

SpringSlices SpringSlices::build(const SpringAdjacency<float>& a, std::size_t node_count) {
  SpringSlices s;
  s.last_node = node_count ? std::uint32_t(node_count - 1) : 0;
  const std::size_t count = (node_count + lanes - 1) / lanes;
  s.start.assign(count + 1, 0);
  for (std::size_t g = 0; g < count; ++g) {
    std::uint32_t width = 0;
    for (std::size_t n = g * lanes; n < std::min(node_count, (g + 1) * lanes); ++n)
      width = std::max(width, a.offset[n + 1] - a.offset[n]);
    s.start[g + 1] = s.start[g] + lanes * width;
  }
  s.other.resize(s.start[count]);
  s.rest.assign(s.start[count], 0.0f);
  s.k.assign(s.start[count], 0.0f);
  for (std::size_t g = 0; g < count; ++g) {
    const std::uint32_t width = (s.start[g + 1] - s.start[g]) / lanes;
    for (std::uint32_t l = 0; l < lanes; ++l) {
      const std::size_t n = std::min(g * lanes + l, node_count - 1);
      const std::uint32_t row = g * lanes + l < node_count ? a.offset[n + 1] - a.offset[n] : 0;
      for (std::uint32_t j = 0; j < width; ++j) {
        const std::size_t e = s.start[g] + std::size_t(lanes) * j + l;
        if (j < row) {
          s.other[e] = a.other[a.offset[n] + j];
          s.rest[e] = a.rest[a.offset[n] + j];
          s.k[e] = a.k[a.offset[n] + j];
        } else {
          s.other[e] = std::uint32_t(n);  // to itself: no force
        }
      }
    }
  }
  return s;
}

#if defined(TSG_CPU_LANES_AVX512)
// Asked here, in code built for any x86-64: cpu_lanes_avx512.cpp may only run once it says yes.
bool cpu_lanes_supported() { return __builtin_cpu_supports("avx512f"); }
#else  // not an x86-64 build: the cpu backend gathers by rows
bool cpu_lanes_supported() { return false; }
void add_slice_springs(const SpringSlices&, std::size_t, const Vec3f*, std::size_t, const Vec3f*,
                       Vec3f*) {
  throw std::logic_error("add_slice_springs: this build has no AVX-512 lanes");
}
void step_free_slice(const LaneStep&, const SpringSlices&, std::size_t, std::uint32_t&, bool&) {
  throw std::logic_error("step_free_slice: this build has no AVX-512 lanes");
}
#endif

}  // namespace tsg
