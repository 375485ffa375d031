// Atomics and order-preserving keys for the cycle's bodies: the hardware's atomics on the
// device, the compiler's (relaxed) on the host, where a launch is a loop that OpenMP may share
// among threads (backends/host_device.h).
#pragma once

#include <cstdint>
#include <cstring>

#include "core/hd.h"

namespace tsg::cuda {

TSG_HD std::uint32_t atomic_add(std::uint32_t* p, std::uint32_t v) {
#if defined(__CUDA_ARCH__)
  return atomicAdd(p, v);
#else
  return __atomic_fetch_add(p, v, __ATOMIC_RELAXED);
#endif
}
// Adds every calling thread's v to *p: on the device summed over the warp first, one atomic per
// warp (all threads of the warp that are still running must call it).
TSG_HD void warp_add(unsigned long long* p, std::uint32_t v) {
#if defined(__CUDA_ARCH__)
  const unsigned mask = __activemask();
  const unsigned sum = __reduce_add_sync(mask, v);
  if (sum && int(threadIdx.x & 31u) == __ffs(int(mask)) - 1) atomicAdd(p, (unsigned long long)sum);
#else
  if (v) __atomic_fetch_add(p, (unsigned long long)v, __ATOMIC_RELAXED);
#endif
}
#if !defined(__CUDA_ARCH__)
// *p = v where better(v, *p), by compare-and-swap.
template <class Better>
void fold_on_host(std::uint32_t* p, std::uint32_t v, Better better) {
  std::uint32_t old = __atomic_load_n(p, __ATOMIC_RELAXED);
  while (better(v, old) &&
         !__atomic_compare_exchange_n(p, &old, v, true, __ATOMIC_RELAXED, __ATOMIC_RELAXED)) {
  }
}
#endif
TSG_HD void atomic_min(std::uint32_t* p, std::uint32_t v) {
#if defined(__CUDA_ARCH__)
  atomicMin(p, v);
#else
  fold_on_host(p, v, [](std::uint32_t a, std::uint32_t b) { return a < b; });
#endif
}
TSG_HD void atomic_max(std::uint32_t* p, std::uint32_t v) {
#if defined(__CUDA_ARCH__)
  atomicMax(p, v);
#else
  fold_on_host(p, v, [](std::uint32_t a, std::uint32_t b) { return a > b; });
#endif
}
// Sets a flag that threads may set at once (all to the same value).
TSG_HD void atomic_set(std::uint32_t* p) {
#if defined(__CUDA_ARCH__)
  *p = 1;
#else
  __atomic_store_n(p, 1u, __ATOMIC_RELAXED);
#endif
}

// A float (double) as a signed integer of the same order, so that bounds reduce with integer
// atomic min / max (exact, order-independent). The map is its own inverse.
template <class R>
struct OrderedKey;
template <>
struct OrderedKey<float> {
  using type = int;
  static constexpr int flip = 0x7fffffff;
};
template <>
struct OrderedKey<double> {
  using type = long long;
  static constexpr long long flip = 0x7fffffffffffffffll;
};
template <class R>
TSG_HD typename OrderedKey<R>::type ordered_key(R value) {
  typename OrderedKey<R>::type i;
  std::memcpy(&i, &value, sizeof i);
  return i >= 0 ? i : i ^ OrderedKey<R>::flip;
}
template <class R>
TSG_HD R from_ordered_key(typename OrderedKey<R>::type key) {
  const typename OrderedKey<R>::type i = key >= 0 ? key : key ^ OrderedKey<R>::flip;
  R value;
  std::memcpy(&value, &i, sizeof value);
  return value;
}

}  // namespace tsg::cuda
