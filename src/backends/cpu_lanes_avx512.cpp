// The cpu backend's lanes (backends/cpu_lanes.h) on AVX-512: core/physics.h's spring_force,
// brownian_kick (with core/philox.h's generator) and step_node, instantiated for lane types of
// sixteen floats and sixteen words. This file
// alone is compiled with -mavx512f and -ffp-contract=off (src/CMakeLists.txt): every lane
// rounds as the scalar code does, so the results equal the node-by-node code's bit for bit
// (tests/backends/test_cpu_lanes.cpp, and the cuda bodies against cpu). The lane types live in
// an anonymous namespace, so nothing compiled here for AVX-512 can stand in for the scalar code
// of another file (nor does this file call the standard library's templates; `nm` shows no
// weak symbol in its object), and it has no static initialiser.
#include <immintrin.h>

#include "backends/cpu_lanes.h"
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
  F16& operator+=(F16 o) {
    v = _mm512_add_ps(v, o.v);
    return *this;
  }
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

// Sixteen 32-bit words with the operations the Philox generator uses.
struct U16 {
  __m512i v = _mm512_setzero_si512();
  U16() = default;
  U16(std::uint32_t s) : v(_mm512_set1_epi32(int(s))) {}
  explicit U16(__m512i w) : v(w) {}
  friend U16 operator^(U16 a, U16 b) { return U16(_mm512_xor_si512(a.v, b.v)); }
  friend U16 operator+(U16 a, U16 b) { return U16(_mm512_add_epi32(a.v, b.v)); }
  friend U16 operator>>(U16 a, int n) { return U16(_mm512_srli_epi32(a.v, unsigned(n))); }
  friend U16 operator<<(U16 a, int n) { return U16(_mm512_slli_epi32(a.v, unsigned(n))); }
};

// Each word read as a signed integer and converted (core/philox.h's symmetric_unit).
template <class R>
R signed_to_real(U16 w) {
  return R(_mm512_cvtepi32_ps(w.v));
}

// The high and low words of a * b in each lane: the products of the even lanes and of the odd
// lanes (32 x 32 -> 64 bits), their halves interleaved again.
void mulhilo(std::uint32_t a, U16 b, U16& hi, U16& lo) {
  const __m512i m = _mm512_set1_epi32(int(a));
  const __m512i even = _mm512_mul_epu32(b.v, m);
  const __m512i odd = _mm512_mul_epu32(_mm512_srli_epi64(b.v, 32), m);
  hi = U16(_mm512_mask_blend_epi32(0xAAAA, _mm512_srli_epi64(even, 32), odd));
  lo = U16(_mm512_mullo_epi32(b.v, m));
}

// Points p[index[l]] of an array of Vec3f.
Vec3<F16> gather(const Vec3f* p, __m512i index) {
  const __m512i at = _mm512_mullo_epi32(index, _mm512_set1_epi32(3));
  const float* base = &p->x;
  return {F16(_mm512_i32gather_ps(at, base, 4)), F16(_mm512_i32gather_ps(at, base + 1, 4)),
          F16(_mm512_i32gather_ps(at, base + 2, 4))};
}

}  // namespace

namespace {

// Node first + l in lane l. (A function, not a constant: nothing in this file may run before
// the processor has been asked, as a static initialiser would.)
__m512i nodes_from(std::uint32_t first) {
  return _mm512_add_epi32(_mm512_set1_epi32(int(first)),
                          _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15));
}

// The points p[index[l]], none of them the array's last, by sixteen loads of four floats (a
// point and the next one's x, not used) and a transpose in each quarter of the registers: the
// same bits as gather's three gathers, and on AMD Zen 4, whose gathers are slow, the spring loop
// in 0.6 of the time (docs/performance.md).
Vec3<F16> load_points(const Vec3f* p, const std::uint32_t* index) {
  auto at = [&](int l) { return _mm_loadu_ps(&p[index[l]].x); };
  auto four = [&](int l) {
    __m512 r = _mm512_castps128_ps512(at(l));
    r = _mm512_insertf32x4(r, at(l + 4), 1);
    r = _mm512_insertf32x4(r, at(l + 8), 2);
    return _mm512_insertf32x4(r, at(l + 12), 3);
  };
  const __m512 a = four(0), b = four(1), c = four(2), d = four(3);
  const __m512 ab_lo = _mm512_unpacklo_ps(a, b), ab_hi = _mm512_unpackhi_ps(a, b);
  const __m512 cd_lo = _mm512_unpacklo_ps(c, d), cd_hi = _mm512_unpackhi_ps(c, d);
  return {F16(_mm512_shuffle_ps(ab_lo, cd_lo, 0x44)), F16(_mm512_shuffle_ps(ab_lo, cd_lo, 0xEE)),
          F16(_mm512_shuffle_ps(ab_hi, cd_hi, 0x44))};
}

// f plus the springs of slice s, whose nodes are at xi.
Vec3<F16> add_springs(const SpringSlices& slices, std::size_t s, const Vec3f* x, Vec3<F16> xi,
                      Vec3<F16> f) {
  const __m512i last = _mm512_set1_epi32(int(slices.last_node));
  for (std::uint32_t e = slices.start[s]; e < slices.start[s + 1]; e += SpringSlices::lanes) {
    const __m512i other = _mm512_loadu_si512(slices.other.data() + e);
    // The last point would be read beyond the array's end: a gather for the few such entries.
    const Vec3<F16> xj = _mm512_cmpeq_epi32_mask(other, last)
                             ? gather(x, other)
                             : load_points(x, slices.other.data() + e);
    f += spring_force(xi, xj, F16(_mm512_loadu_ps(slices.rest.data() + e)),
                      F16(_mm512_loadu_ps(slices.k.data() + e)));
  }
  return f;
}

// The sixteen points p[0, 16) in lanes: their 48 floats read as three vectors a, b, c and each
// coordinate picked out in two permutes (first from a and b, then the rest from c), instead of
// a gather of sixteen loads.
Vec3<F16> load_block(const Vec3f* p) {
  const float* f = &p->x;
  const __m512 a = _mm512_loadu_ps(f), b = _mm512_loadu_ps(f + 16), c = _mm512_loadu_ps(f + 32);
  auto pick = [&](__m512i from_ab, __m512i from_c) {
    return F16(_mm512_permutex2var_ps(_mm512_permutex2var_ps(a, from_ab, b), from_c, c));
  };
  return {pick(_mm512_setr_epi32(0, 3, 6, 9, 12, 15, 18, 21, 24, 27, 30, 0, 0, 0, 0, 0),
               _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 17, 20, 23, 26, 29)),
          pick(_mm512_setr_epi32(1, 4, 7, 10, 13, 16, 19, 22, 25, 28, 31, 0, 0, 0, 0, 0),
               _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 18, 21, 24, 27, 30)),
          pick(_mm512_setr_epi32(2, 5, 8, 11, 14, 17, 20, 23, 26, 29, 0, 0, 0, 0, 0, 0),
               _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 16, 19, 22, 25, 28, 31))};
}

// The inverse: the lanes' sixteen points written to p[0, 16) as three vectors of 48 floats,
// each made of x and y first, then z.
void store_block(Vec3f* p, Vec3<F16> v) {
  float* f = &p->x;
  auto put = [&](float* to, __m512i from_xy, __m512i from_z) {
    _mm512_storeu_ps(
        to, _mm512_permutex2var_ps(_mm512_permutex2var_ps(v.x.v, from_xy, v.y.v), from_z, v.z.v));
  };
  put(f, _mm512_setr_epi32(0, 16, 0, 1, 17, 0, 2, 18, 0, 3, 19, 0, 4, 20, 0, 5),
      _mm512_setr_epi32(0, 1, 16, 3, 4, 17, 6, 7, 18, 9, 10, 19, 12, 13, 20, 15));
  put(f + 16, _mm512_setr_epi32(21, 0, 6, 22, 0, 7, 23, 0, 8, 24, 0, 9, 25, 0, 10, 26),
      _mm512_setr_epi32(0, 21, 2, 3, 22, 5, 6, 23, 8, 9, 24, 11, 12, 25, 14, 15));
  put(f + 32, _mm512_setr_epi32(0, 11, 27, 0, 12, 28, 0, 13, 29, 0, 14, 30, 0, 15, 31, 0),
      _mm512_setr_epi32(26, 1, 2, 27, 4, 5, 28, 7, 8, 29, 10, 11, 30, 13, 14, 31));
}

__mmask16 finite(F16 a) {  // a - a is 0 exactly when a is finite
  return _mm512_cmp_ps_mask(_mm512_sub_ps(a.v, a.v), _mm512_setzero_ps(), _CMP_EQ_OQ);
}

}  // namespace

void add_slice_springs(const SpringSlices& slices, std::size_t s, const Vec3f* x,
                       std::size_t node_count, const Vec3f* contact, Vec3f* out) {
  constexpr std::uint32_t lanes = SpringSlices::lanes;
  const __m512i node = _mm512_min_epu32(nodes_from(std::uint32_t(s * lanes)),
                                        _mm512_set1_epi32(int(node_count - 1)));
  const Vec3<F16> f = add_springs(slices, s, x, gather(x, node), gather(contact, node));
  alignas(64) float c[3][lanes];
  _mm512_store_ps(c[0], f.x.v);
  _mm512_store_ps(c[1], f.y.v);
  _mm512_store_ps(c[2], f.z.v);
  for (std::uint32_t l = 0; l < lanes; ++l) out[l] = {c[0][l], c[1][l], c[2][l]};
}

void step_free_slice(const LaneStep& in, const SpringSlices& slices, std::size_t s,
                     std::uint32_t& bad, bool& rebuild) {
  const std::uint32_t first = std::uint32_t(s * SpringSlices::lanes);
  const __m512i node = nodes_from(first);
  Vec3<F16> x = load_block(in.x + first), v = load_block(in.v + first);
  const Vec3<F16> f = add_springs(slices, s, in.x, x, load_block(in.contact + first));
  const CycleConstants<float>& c = in.c;
  step_node(x, v, f, static_cast<Vec3<F16>*>(nullptr), F16(c.keep), [&](Vec3<F16>& g) {
    add_outside(
        g, load_block(in.trap + first), Vec3<F16>{c.gravity.x, c.gravity.y, c.gravity.z},
        in.external != nullptr, [&] { return load_block(in.external + first); }, c.kick > 0,
        [&] { return brownian_kick(random_words_of(c.seed, U16(node), in.cycle), F16(c.kick)); });
  });
  store_block(in.x_next + first, x);
  store_block(in.v + first, v);
  const __mmask16 ok = finite(x.x) & finite(x.y) & finite(x.z) & finite(v.x) & finite(v.y) &
                       finite(v.z);
  if (ok != 0xFFFF) {
    const std::uint32_t i = first + std::uint32_t(__builtin_ctz(~ok & 0xFFFFu));
    bad = i < bad ? i : bad;
  }
  // calls_for_rebuild (core/neighbour_list.h) on every lane: !(moved2 < rebuild_move2)
  const Vec3<F16> d = x - load_block(in.x_build + first);
  const F16 d2 = dot(d, d);
  const __m128i flags = _mm_loadu_si128(reinterpret_cast<const __m128i*>(in.is_particle + first));
  const __mmask16 particle = _mm512_test_epi32_mask(_mm512_cvtepu8_epi32(flags),
                                                    _mm512_set1_epi32(0xFF));
  if (particle & _mm512_cmp_ps_mask(d2.v, _mm512_set1_ps(in.rebuild_move2), _CMP_NLT_UQ))
    rebuild = true;
}

}  // namespace tsg
