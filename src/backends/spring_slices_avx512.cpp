// The sliced spring gather (backends/spring_slices.h) on AVX-512: core/physics.h's spring_force
// instantiated for a lane type of sixteen floats. This file alone is compiled with -mavx512f and
// -ffp-contract=off (src/CMakeLists.txt): every lane rounds as the scalar code does, so the sums
// equal add_springs's bit for bit (tests/backends: cuda bodies on the host against cpu). The lane
// types live in an anonymous namespace, so nothing compiled here for AVX-512 can stand in for
// the scalar code of another file.
#include <immintrin.h>

#include "backends/spring_slices.h"
#include "core/physics.h"

namespace tsg {
namespace {

struct Mask16 {
  __mmask16 bits;
};

// Sixteen floats with the operations spring_force uses.
struct F16 {
  __m512 v = _mm512_setzero_ps();
  F16() = default;
  F16(float s) : v(_mm512_set1_ps(s)) {}
  explicit F16(__m512 w) : v(w) {}
  F16& operator+=(F16 o) { v = _mm512_add_ps(v, o.v); return *this; }
  friend F16 operator+(F16 a, F16 b) { return F16(_mm512_add_ps(a.v, b.v)); }
  friend F16 operator-(F16 a, F16 b) { return F16(_mm512_sub_ps(a.v, b.v)); }
  friend F16 operator*(F16 a, F16 b) { return F16(_mm512_mul_ps(a.v, b.v)); }
  friend F16 operator/(F16 a, F16 b) { return F16(_mm512_div_ps(a.v, b.v)); }
  friend Mask16 operator==(F16 a, F16 b) { return {_mm512_cmp_ps_mask(a.v, b.v, _CMP_EQ_OQ)}; }
  friend F16 sqrt(F16 a) { return F16(_mm512_sqrt_ps(a.v)); }
};

Vec3<F16> choose(Mask16 c, Vec3<F16> a, Vec3<F16> b) {
  return {F16(_mm512_mask_blend_ps(c.bits, b.x.v, a.x.v)),
          F16(_mm512_mask_blend_ps(c.bits, b.y.v, a.y.v)),
          F16(_mm512_mask_blend_ps(c.bits, b.z.v, a.z.v))};
}

// Points p[index[l]] of an array of Vec3f.
Vec3<F16> gather(const Vec3f* p, __m512i index) {
  const __m512i at = _mm512_mullo_epi32(index, _mm512_set1_epi32(3));
  const float* base = &p->x;
  return {F16(_mm512_i32gather_ps(at, base, 4)), F16(_mm512_i32gather_ps(at, base + 1, 4)),
          F16(_mm512_i32gather_ps(at, base + 2, 4))};
}

}  // namespace

bool spring_slices_supported() { return __builtin_cpu_supports("avx512f"); }

void add_slice_springs(const SpringSlices& slices, std::size_t s, const Vec3f* x,
                       std::size_t node_count, const Vec3f* contact, Vec3f* out) {
  constexpr std::uint32_t lanes = SpringSlices::lanes;
  const __m512i lane = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  const __m512i node = _mm512_min_epu32(_mm512_add_epi32(_mm512_set1_epi32(int(s * lanes)), lane),
                                        _mm512_set1_epi32(int(node_count - 1)));
  const Vec3<F16> xi = gather(x, node);
  Vec3<F16> f = gather(contact, node);
  for (std::uint32_t e = slices.start[s]; e < slices.start[s + 1]; e += lanes) {
    const __m512i other = _mm512_loadu_si512(slices.other.data() + e);
    f += spring_force(xi, gather(x, other), F16(_mm512_loadu_ps(slices.rest.data() + e)),
                      F16(_mm512_loadu_ps(slices.k.data() + e)));
  }
  alignas(64) float c[3][lanes];
  _mm512_store_ps(c[0], f.x.v);
  _mm512_store_ps(c[1], f.y.v);
  _mm512_store_ps(c[2], f.z.v);
  for (std::uint32_t l = 0; l < lanes; ++l) out[l] = {c[0][l], c[1][l], c[2][l]};
}

}  // namespace tsg
