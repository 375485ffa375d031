// Atomics and order-preserving keys for the cycle's bodies: the hardware's atomics on the
// device; on the host, where a launch is a loop that OpenMP may share among threads
// (backends/host_device.h), plain operations where the executor sees to it that no two threads
// meet.
#pragma once

#include <cstdint>
#include <cstring>

#include "core/hd.h"

namespace tsg::cuda {

// On the host these are plain operations: the host's executors run the bodies that count with
// atomic_add on one thread, and give every other thread its own run counters (cpu.cpp).
TSG_HD std::uint32_t atomic_add(std::uint32_t* p, std::uint32_t v) {
#if defined(__CUDA_ARCH__)
  return atomicAdd(p, v);
#else
  const std::uint32_t old = *p;
  *p += v;
  return old;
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
  *p += v;
#endif
}
TSG_HD void atomic_min(std::uint32_t* p, std::uint32_t v) {
#if defined(__CUDA_ARCH__)
  atomicMin(p, v);
#else
  *p = v < *p ? v : *p;
#endif
}
TSG_HD void atomic_max(std::uint32_t* p, std::uint32_t v) {
#if defined(__CUDA_ARCH__)
  atomicMax(p, v);
#else
  *p = v > *p ? v : *p;
#endif
}
// Sets a flag that threads may set at once, on the host too.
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
