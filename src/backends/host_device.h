// The host as the Device of ResidentBackend (backends/cuda/resident_backend.h): buffers are
// std::vectors, and a run is record_cycle (backends/cuda/cycle.h) cycle by cycle with an
// executor of the host: the cpu backend's OpenMP executor (cpu.cpp), or a serial one (the
// tests run the cuda backend's bodies so, tests/backends/cuda_host_device.h).
//
// Besides cycle.h's three calls, such an executor provides prepare(nodes, springs), called
// when a system is loaded and when its springs change (the cpu backend picks its threads and
// slices the springs for its lanes there), and threads(), how many it runs on.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "backends/cuda/cycle.h"
#include "core/adjacency.h"
#include "core/backend.h"

namespace tsg {

template <class Exec>
class HostDevice {
 public:
  template <class T>
  using Buffer = std::vector<T>;

  HostDevice(Exec exec, std::string name) : exec_(std::move(exec)), name_(std::move(name)) {}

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
  std::string name() const { return name_; }
  std::vector<StepTime> step_times() const { return {}; }
  // The threads of the host's own share of a cycle (the overdamped step): the executor's.
  int host_threads() const { return exec_.threads(); }

  template <class R>
  void prepare(std::size_t nodes, const SpringAdjacency<R>& springs) {
    exec_.prepare(nodes, springs);
  }
  // Cycle by cycle, until a cycle leaves a bad node (the rest would do nothing).
  template <class R>
  void run_cycles(const cuda::CycleData<R>& d, int parity, std::uint64_t cycles) {
    for (std::uint64_t c = 0; c < cycles && !d.run->stopped; ++c, parity ^= 1)
      cuda::record_cycle(exec_, d, parity);
  }
  // The first half of an overdamped cycle (cuda/cycle.h: record_explicit_forces).
  template <class R>
  void explicit_forces(const cuda::CycleData<R>& d, int parity) {
    cuda::record_explicit_forces(exec_, d, parity);
  }
  template <class R>
  void refill(const cuda::CycleData<R>& d) {
    cuda::record_refill(exec_, d);
  }
  template <class Body>
  void apply(std::size_t n, const Body& body) {
    exec_.for_each("apply", n, body);
  }

 private:
  Exec exec_;
  std::string name_;
};

}  // namespace tsg
