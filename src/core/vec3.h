// A 3-vector of float (fast backends) or double (reference, host-side state).
#pragma once

#include <cmath>

#include "core/hd.h"

namespace tsg {

template <class R>
struct Vec3 {
  R x{}, y{}, z{};

  template <class S>
  TSG_HD explicit operator Vec3<S>() const {
    return {S(x), S(y), S(z)};
  }

  TSG_HD Vec3& operator+=(Vec3 o) {
    x += o.x;
    y += o.y;
    z += o.z;
    return *this;
  }
  TSG_HD Vec3& operator-=(Vec3 o) {
    x -= o.x;
    y -= o.y;
    z -= o.z;
    return *this;
  }
  TSG_HD Vec3& operator*=(R s) {
    x *= s;
    y *= s;
    z *= s;
    return *this;
  }
  friend TSG_HD Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
  friend TSG_HD Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
  friend TSG_HD Vec3 operator-(Vec3 a) { return {-a.x, -a.y, -a.z}; }
  friend TSG_HD Vec3 operator*(Vec3 a, R s) { return {a.x * s, a.y * s, a.z * s}; }
  friend TSG_HD Vec3 operator*(R s, Vec3 a) { return {a.x * s, a.y * s, a.z * s}; }
  friend TSG_HD bool operator==(Vec3 a, Vec3 b) { return a.x == b.x && a.y == b.y && a.z == b.z; }
};

using Vec3f = Vec3<float>;
using Vec3d = Vec3<double>;

template <class R>
TSG_HD R dot(Vec3<R> a, Vec3<R> b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

// sqrt found by argument-dependent lookup too, so that the physics also runs on SIMD lanes
// (backends/cpu_lanes_avx512.cpp).
template <class R>
TSG_HD R norm(Vec3<R> a) {
  using std::sqrt;
  return sqrt(dot(a, a));
}

// c ? a : b with both evaluated; SIMD lane types overload it with a mask for c.
template <class T>
TSG_HD T choose(bool c, T a, T b) {
  return c ? a : b;
}

template <class R>
TSG_HD Vec3<R> cross(Vec3<R> a, Vec3<R> b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// a / |a|; the zero vector stays zero.
template <class R>
TSG_HD Vec3<R> normalized(Vec3<R> a) {
  const R n = norm(a);
  return n > R(0) ? a * (R(1) / n) : a;
}

template <class R>
TSG_HD bool is_finite(Vec3<R> a) {
  return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z);
}

}  // namespace tsg
