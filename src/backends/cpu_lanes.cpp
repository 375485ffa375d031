#include "backends/cpu_lanes.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace tsg {

SpringSlices SpringSlices::build(std::span<const Spring> springs, const SpringAdjacency<float>& a,
                                 std::size_t node_count) {
  constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  SpringSlices s;
  const std::size_t count = (node_count + lanes - 1) / lanes;
  s.start.assign(count + 1, 0);
  for (std::size_t g = 0; g < count; ++g) {
    std::uint32_t width = 0;
    for (std::size_t n = g * lanes; n < std::min(node_count, (g + 1) * lanes); ++n)
      width = std::max(width, a.offset[n + 1] - a.offset[n]);
    s.start[g + 1] = s.start[g] + lanes * width;
  }
  const std::uint32_t entries = s.start[count];
  // Where each CSR entry sits, which CSR entry sits at each place (none: padding), and the
  // entry of the same spring's other end (none for a spring from a node to itself), found by
  // making the entries again in the order SpringAdjacency::build makes them.
  std::vector<std::uint32_t> at(a.other.size()), entry_of(entries, none);
  std::vector<std::uint32_t> partner(a.other.size(), none);
  for (std::size_t n = 0; n < node_count; ++n)
    for (std::uint32_t j = 0; j < a.offset[n + 1] - a.offset[n]; ++j) {
      at[a.offset[n] + j] = s.start[n / lanes] + lanes * j + std::uint32_t(n % lanes);
      entry_of[at[a.offset[n] + j]] = a.offset[n] + j;
    }
  std::vector<std::uint32_t> fill(a.offset.begin(), a.offset.end() - 1);
  for (const Spring& spring : springs) {
    const std::uint32_t ea = fill[spring.a]++, eb = fill[spring.b]++;
    if (spring.a != spring.b) partner[ea] = eb, partner[eb] = ea;
  }
  // Readers from the last row back: a row with springs, each ending in another row that writes.
  const std::uint32_t rows = entries / lanes;
  s.reader.assign(rows, 0);
  for (std::uint32_t r = rows; r-- > 0;) {
    bool springs_here = false, all_written = true;
    for (std::uint32_t l = 0; l < lanes; ++l) {
      const std::uint32_t e = entry_of[r * lanes + l];
      if (e == none) continue;
      springs_here = true;
      const std::uint32_t row = partner[e] == none ? r : at[partner[e]] / lanes;
      all_written = all_written && row != r && !s.reader[row];
    }
    s.reader[r] = springs_here && all_written;
  }
  s.other.resize(entries);
  s.rest.assign(entries, 0.0f);
  s.k.assign(entries, 0.0f);
  for (std::uint32_t p = 0; p < entries; ++p) {
    const std::uint32_t e = entry_of[p];
    if (s.reader[p / lanes]) {
      s.other[p] = e == none ? entries : at[partner[e]];  // padding: the zero stretch
      s.k[p] = e == none ? 0.0f : -a.k[e];
    } else if (e != none) {
      s.other[p] = a.other[e];
      s.rest[p] = a.rest[e];
      s.k[p] = a.k[e];
    } else {  // padding: a spring from the slice's node (or its last) to itself
      const std::size_t g = std::upper_bound(s.start.begin(), s.start.end(), p) - s.start.begin() - 1;
      s.other[p] = std::uint32_t(std::min(g * lanes + p % lanes, node_count - 1));
    }
  }
  s.stretch_x.assign(entries + 1, 0.0f);
  s.stretch_y.assign(entries + 1, 0.0f);
  s.stretch_z.assign(entries + 1, 0.0f);
  return s;
}

#if defined(TSG_CPU_LANES_AVX512)
// Asked here, in code built for any x86-64: cpu_lanes_avx512.cpp may only run once it says yes.
bool cpu_lanes_supported() { return __builtin_cpu_supports("avx512f"); }
#else  // not an x86-64 build: the cpu backend gathers by rows
bool cpu_lanes_supported() { return false; }
void stretch_slice(SpringSlices&, std::size_t, const Vec3f*, std::size_t) {
  throw std::logic_error("stretch_slice: this build has no AVX-512 lanes");
}
void add_slice_springs(const SpringSlices&, std::size_t, const Vec3f*, std::size_t, Vec3f*) {
  throw std::logic_error("add_slice_springs: this build has no AVX-512 lanes");
}
void step_free_slice(const LaneStep&, const SpringSlices&, std::size_t, std::uint32_t&, bool&) {
  throw std::logic_error("step_free_slice: this build has no AVX-512 lanes");
}
#endif

}  // namespace tsg
