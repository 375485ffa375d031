// The cuda backend's cycle (src/backends/cuda/cycle.h) with the host as its device
// (backends/host_device.h) and a serial executor: each launch is a loop over the launch grid.
// What differs on a GPU is only the launch, the reductions and the memory; everything the
// kernels compute is tested through this.
#pragma once

#include <memory>
#include <numeric>
#include <string>

#include "backends/cpu.h"
#include "backends/cuda/resident_backend.h"
#include "backends/host_device.h"

namespace tsg::test {

struct SerialExec {
  template <class R>
  void prepare(std::size_t, const SpringAdjacency<R>&) {}
  int threads() const { return 1; }
  template <class Body>
  void for_each(const char*, std::size_t n, const Body& body) {
    if (!body.active()) return;
    for (std::size_t i = 0; i < n; ++i) body(std::uint32_t(i));
  }
  template <class Body, class Build>
  void bounds(const char*, std::size_t n, const Body& body, Build* build) {
    if (!body.active()) return;
    for (std::size_t i = 0; i < n; ++i) cuda::add_to_bounds(*build, body(std::uint32_t(i)));
  }
  template <class Body>
  void exclusive_scan(const char*, std::uint32_t* data, std::size_t n, std::uint32_t*,
                      const Body& body) {
    if (body.active()) std::exclusive_scan(data, data + n, data, 0u);
  }
};

template <class R>
std::unique_ptr<Backend> make_cuda_bodies_on_host(
    std::uint32_t row_capacity = cuda::initial_row_capacity, double skin = tuned_skin) {
  return std::make_unique<cuda::ResidentBackend<R, HostDevice<SerialExec>>>(
      HostDevice<SerialExec>(SerialExec{}, "host"), "cuda bodies on the host", skin, row_capacity);
}

}  // namespace tsg::test
