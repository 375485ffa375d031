// The cuda backend's cycle (src/backends/cuda/cycle.h) with the host as its device: each launch
// is a serial loop over the launch grid. What differs on a GPU is only the launch, the
// reductions and the memory; everything the kernels compute is tested through this.
#pragma once

#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "backends/cpu.h"
#include "backends/cuda/resident_backend.h"

namespace tsg::test {

struct HostExec {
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

struct HostDevice {
  template <class T>
  using Buffer = std::vector<T>;
  template <class T>
  void upload(Buffer<T>& b, const std::vector<T>& host) {
    b = host;
  }
  template <class T>
  void zero(Buffer<T>& b, std::size_t n) {
    b.assign(n, T{});
  }
  template <class T>
  void download(std::vector<T>& host, const Buffer<T>& b, std::size_t n) const {
    host.assign(b.begin(), b.begin() + std::ptrdiff_t(n));
  }
  std::size_t scan_scratch(std::size_t) const { return 0; }
  std::string name() const { return "host"; }
  std::vector<StepTime> step_times() const { return {}; }
  template <class R>
  void run_cycles(const cuda::CycleData<R>& d, int parity, std::uint64_t cycles) {
    HostExec exec;
    for (std::uint64_t c = 0; c < cycles; ++c, parity ^= 1) cuda::record_cycle(exec, d, parity);
  }
  template <class Body>
  void apply(std::size_t n, const Body& body) {
    HostExec().for_each("apply", n, body);
  }
  template <class R>
  void refill(const cuda::CycleData<R>& d) {
    HostExec exec;
    cuda::record_refill(exec, d);
  }
};

template <class R>
std::unique_ptr<Backend> make_cuda_bodies_on_host(
    std::uint32_t row_capacity = cuda::initial_row_capacity, double skin = default_skin) {
  return std::make_unique<cuda::ResidentBackend<R, HostDevice>>(
      HostDevice{}, "cuda bodies on the host", skin, row_capacity);
}

}  // namespace tsg::test
