// The cuda backend: ResidentBackend (backends/cuda/resident_backend.h) on a CudaDevice, whose
// executor turns each step of cycle.h into a kernel launch. Cycles are captured once into CUDA
// graphs (16 cycles, and single cycles for the remainder) and replayed; the host only uploads
// the environment and the counters before a run and reads the counters after it.
// TSG_CUDA_PROFILE=1 runs without graphs and times every launch with events (step_times()).
#include "backends/cuda.h"

#include <cuda_runtime.h>

#include <cub/block/block_load.cuh>
#include <cub/block/block_reduce.cuh>
#include <cub/block/block_scan.cuh>
#include <cub/block/block_store.cuh>

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "backends/cuda/resident_backend.h"
#include "core/error.h"

namespace tsg {
namespace {

void check(cudaError_t e, const char* what) {
  if (e != cudaSuccess)
    throw std::runtime_error(std::string("cuda backend: ") + what + ": " + cudaGetErrorString(e));
}

// An array in device memory; resize reallocates (contents undefined) only when the size changes.
template <class T>
class DeviceArray {
 public:
  DeviceArray() = default;
  DeviceArray(const DeviceArray&) = delete;
  DeviceArray& operator=(const DeviceArray&) = delete;
  ~DeviceArray() { cudaFree(p_); }
  T* data() { return p_; }
  const T* data() const { return p_; }
  std::size_t size() const { return n_; }
  void resize(std::size_t n) {
    if (n == n_) return;
    cudaFree(p_);
    p_ = nullptr;
    n_ = 0;
    if (n > 0) check(cudaMalloc(&p_, n * sizeof(T)), "cudaMalloc");
    n_ = n;
  }

 private:
  T* p_ = nullptr;
  std::size_t n_ = 0;
};

constexpr int block = 256;
constexpr int scan_items = 16;
constexpr std::uint32_t scan_tile = block * scan_items;

unsigned blocks(std::size_t n, std::size_t per_block = block) {
  return unsigned((n + per_block - 1) / per_block);
}

// Grid-stride loops: a launch has at most a few blocks per multiprocessor, so the steps that
// are switched off (the list build in most cycles) cost little more than the launch.
template <class Body>
__global__ void for_each_kernel(Body body, std::uint32_t n) {
  if (!body.active()) return;
  for (std::uint32_t i = blockIdx.x * blockDim.x + threadIdx.x; i < n; i += gridDim.x * blockDim.x)
    body(i);
}

// Bounds of body(i): each thread folds its points, then a block reduction per coordinate and
// one integer atomic per block.
template <class R, class Body>
__global__ void bounds_kernel(Body body, std::uint32_t n, cuda::BuildState<R>* build) {
  if (!body.active()) return;
  using Key = typename cuda::OrderedKey<R>::type;
  using Reduce = cub::BlockReduce<Key, block>;
  __shared__ typename Reduce::TempStorage tmp;
  Key lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = cuda::ordered_key(std::numeric_limits<R>::max());
    hi[a] = cuda::ordered_key(std::numeric_limits<R>::lowest());
  }
  const std::uint32_t stride = gridDim.x * blockDim.x;
  for (std::uint32_t i = blockIdx.x * blockDim.x + threadIdx.x; i < n; i += stride) {
    const Vec3<R> p = body(i);
    const R c[3] = {p.x, p.y, p.z};
    for (int a = 0; a < 3; ++a) {
      const Key k = cuda::ordered_key(c[a]);
      lo[a] = k < lo[a] ? k : lo[a];
      hi[a] = k > hi[a] ? k : hi[a];
    }
  }
  for (int a = 0; a < 3; ++a) {
    const Key l = Reduce(tmp).Reduce(lo[a], [](Key x, Key y) { return x < y ? x : y; });
    __syncthreads();
    const Key h = Reduce(tmp).Reduce(hi[a], [](Key x, Key y) { return x > y ? x : y; });
    __syncthreads();
    if (threadIdx.x == 0) {
      atomicMin(&build->lo[a], l);
      atomicMax(&build->hi[a], h);
    }
  }
}

// Exclusive scan in three passes: tile sums, their scan (one block), each tile's scan. The
// first and last loop over tiles (grid-stride), like the other kernels.
template <class Body>
__global__ void tile_sums_kernel(Body body, const std::uint32_t* data, std::uint32_t n,
                                 std::uint32_t* partial, std::uint32_t tiles) {
  if (!body.active()) return;
  using Reduce = cub::BlockReduce<std::uint32_t, block>;
  __shared__ typename Reduce::TempStorage tmp;
  for (std::uint32_t t = blockIdx.x; t < tiles; t += gridDim.x) {
    const std::size_t base = std::size_t(t) * scan_tile;
    std::uint32_t sum = 0;
    for (int j = 0; j < scan_items; ++j) {
      const std::size_t idx = base + std::size_t(j) * block + threadIdx.x;
      if (idx < n) sum += data[idx];
    }
    const std::uint32_t total = Reduce(tmp).Sum(sum);
    if (threadIdx.x == 0) partial[t] = total;
    __syncthreads();
  }
}

template <class Body>
__global__ void scan_partials_kernel(Body body, std::uint32_t* partial, std::uint32_t tiles) {
  if (!body.active()) return;
  using Scan = cub::BlockScan<std::uint32_t, block>;
  __shared__ typename Scan::TempStorage tmp;
  std::uint32_t carry = 0;
  for (std::uint32_t base = 0; base < tiles; base += block) {
    const std::uint32_t idx = base + threadIdx.x;
    const std::uint32_t v = idx < tiles ? partial[idx] : 0;
    std::uint32_t out, total;
    Scan(tmp).ExclusiveSum(v, out, total);
    if (idx < tiles) partial[idx] = out + carry;
    carry += total;
    __syncthreads();
  }
}

template <class Body>
__global__ void scan_tiles_kernel(Body body, std::uint32_t* data, std::uint32_t n,
                                  const std::uint32_t* partial, std::uint32_t tiles) {
  if (!body.active()) return;
  using Load = cub::BlockLoad<std::uint32_t, block, scan_items, cub::BLOCK_LOAD_WARP_TRANSPOSE>;
  using Store = cub::BlockStore<std::uint32_t, block, scan_items, cub::BLOCK_STORE_WARP_TRANSPOSE>;
  using Scan = cub::BlockScan<std::uint32_t, block>;
  __shared__ union {
    typename Load::TempStorage load;
    typename Store::TempStorage store;
    typename Scan::TempStorage scan;
  } tmp;
  for (std::uint32_t t = blockIdx.x; t < tiles; t += gridDim.x) {
    const std::size_t base = std::size_t(t) * scan_tile;
    const int valid = int(n - base < scan_tile ? n - base : scan_tile);
    std::uint32_t items[scan_items];
    Load(tmp.load).Load(data + base, items, valid, 0u);
    __syncthreads();
    Scan(tmp.scan).ExclusiveSum(items, items);
    __syncthreads();
    const std::uint32_t prefix = partial[t];
    for (std::uint32_t& x : items) x += prefix;
    Store(tmp.store).Store(data + base, items, valid);
    __syncthreads();
  }
}

// Launch timing by events, per step name (TSG_CUDA_PROFILE=1).
class StepTimer {
 public:
  ~StepTimer() {
    for (auto& e : events_) {
      cudaEventDestroy(e.first);
      cudaEventDestroy(e.second);
    }
  }
  template <class Launch>
  void time(const char* step, cudaStream_t s, Launch&& launch) {
    if (used_ == events_.size()) {
      std::pair<cudaEvent_t, cudaEvent_t> e;
      check(cudaEventCreate(&e.first), "cudaEventCreate");
      check(cudaEventCreate(&e.second), "cudaEventCreate");
      events_.push_back(e);
    }
    check(cudaEventRecord(events_[used_].first, s), "cudaEventRecord");
    launch();
    check(cudaEventRecord(events_[used_].second, s), "cudaEventRecord");
    pending_.push_back(step);
    ++used_;
  }
  // Waits for the timed launches and adds them up.
  void collect() {
    for (std::size_t k = 0; k < used_; ++k) {
      check(cudaEventSynchronize(events_[k].second), "cudaEventSynchronize");
      float ms = 0;
      check(cudaEventElapsedTime(&ms, events_[k].first, events_[k].second), "cudaEventElapsedTime");
      StepTime& t = entry(pending_[k]);
      ++t.launches;
      t.seconds += 1e-3 * double(ms);
    }
    used_ = 0;
    pending_.clear();
  }
  std::vector<StepTime> times;

 private:
  StepTime& entry(const std::string& step) {
    for (StepTime& t : times)
      if (t.step == step) return t;
    times.push_back({step});
    return times.back();
  }
  std::vector<std::pair<cudaEvent_t, cudaEvent_t>> events_;
  std::vector<std::string> pending_;
  std::size_t used_ = 0;
};

// cycle.h's executor: each step a kernel launch into one stream (timed when a timer is given).
struct CudaExec {
  cudaStream_t stream;
  unsigned max_blocks;  // per grid-stride launch
  StepTimer* timer = nullptr;

  unsigned grid(std::size_t n) const { return std::min(blocks(n), max_blocks); }

  template <class Launch>
  void launch(const char* step, Launch&& l) {
    if (timer) {
      timer->time(step, stream, l);
    } else {
      l();
    }
  }
  template <class Body>
  void for_each(const char* step, std::size_t n, const Body& body) {
    if (n == 0) return;
    launch(step, [&] { for_each_kernel<<<grid(n), block, 0, stream>>>(body, std::uint32_t(n)); });
  }
  template <class Body, class R>
  void bounds(const char* step, std::size_t n, const Body& body, cuda::BuildState<R>* build) {
    if (n == 0) return;
    launch(step,
           [&] { bounds_kernel<R><<<grid(n), block, 0, stream>>>(body, std::uint32_t(n), build); });
  }
  template <class Body>
  void exclusive_scan(const char* step, std::uint32_t* data, std::size_t n, std::uint32_t* partial,
                      const Body& body) {
    const unsigned tiles = blocks(n, scan_tile), g = std::min(tiles, max_blocks);
    launch(step, [&] {
      tile_sums_kernel<<<g, block, 0, stream>>>(body, data, std::uint32_t(n), partial, tiles);
      scan_partials_kernel<<<1, block, 0, stream>>>(body, partial, tiles);
      scan_tiles_kernel<<<g, block, 0, stream>>>(body, data, std::uint32_t(n), partial, tiles);
    });
  }
};

class CudaDevice {
 public:
  template <class T>
  using Buffer = DeviceArray<T>;
  static constexpr int cycles_per_graph = 16;

  CudaDevice() {
    check(cudaStreamCreateWithFlags(&stream_, cudaStreamNonBlocking), "cudaStreamCreate");
    int dev = 0, sms = 0;
    check(cudaGetDevice(&dev), "cudaGetDevice");
    check(cudaDeviceGetAttribute(&sms, cudaDevAttrMultiProcessorCount, dev), "multiprocessors");
    max_blocks_ = unsigned(8 * sms);  // 2048 threads per multiprocessor at 256 per block
    const char* profile = std::getenv("TSG_CUDA_PROFILE");
    if (profile && std::string(profile) == "1") timer_ = std::make_unique<StepTimer>();
  }
  CudaDevice(CudaDevice&& o) noexcept
      : stream_(std::exchange(o.stream_, nullptr)),
        max_blocks_(o.max_blocks_),
        timer_(std::move(o.timer_)) {}
  CudaDevice(const CudaDevice&) = delete;
  ~CudaDevice() {
    forget_graphs();
    if (stream_) cudaStreamDestroy(stream_);
  }

  template <class T>
  void upload(Buffer<T>& b, const std::vector<T>& host) {
    b.resize(host.size());
    if (!host.empty())
      check(cudaMemcpyAsync(b.data(), host.data(), host.size() * sizeof(T), cudaMemcpyHostToDevice,
                            stream_),
            "upload");
  }
  template <class T>
  void zero(Buffer<T>& b, std::size_t n) {
    b.resize(n);
    if (n > 0) check(cudaMemsetAsync(b.data(), 0, n * sizeof(T), stream_), "cudaMemset");
  }
  template <class T>
  void download(std::vector<T>& host, const Buffer<T>& b, std::size_t n) const {
    host.resize(n);
    if (n > 0)
      check(cudaMemcpyAsync(host.data(), b.data(), n * sizeof(T), cudaMemcpyDeviceToHost, stream_),
            "download");
    check(cudaStreamSynchronize(stream_), "a kernel of the cycle");
  }
  std::size_t scan_scratch(std::size_t n) const { return blocks(n, scan_tile); }
  void prepare(std::size_t, const SpringAdjacency<float>&) {}
  int host_threads() const { return 1; }  // for the host's share of a cycle (none runs here)
  std::string name() const { return cuda_device_name(); }

  void run_cycles(const cuda::CycleData<float>& d, int parity, std::uint64_t cycles) {
    if (timer_) {
      CudaExec exec{stream_, max_blocks_, timer_.get()};
      for (std::uint64_t c = 0; c < cycles; ++c, parity ^= 1) {
        cuda::record_cycle(exec, d, parity);
        timer_->collect();
      }
      profiled_ = d;
      return;
    }
    if (!(d == recorded_for_)) {  // other buffers or sizes: record again
      forget_graphs();
      recorded_for_ = d;
    }
    for (; cycles >= cycles_per_graph; cycles -= cycles_per_graph)
      replay(block_[parity], d, parity, cycles_per_graph);
    for (; cycles > 0; --cycles, parity ^= 1) replay(single_[parity], d, parity, 1);
    check(cudaGetLastError(), "graph launch");
  }

  void refill(const cuda::CycleData<float>& d) {
    CudaExec exec{stream_, max_blocks_};
    cuda::record_refill(exec, d);
    check(cudaGetLastError(), "neighbour list refill");
  }

  template <class Body>
  void apply(std::size_t n, const Body& body) {
    CudaExec{stream_, max_blocks_}.for_each("apply", n, body);
    check(cudaGetLastError(), "apply");
  }

  std::vector<StepTime> step_times() const {
    if (!timer_) return {};
    std::vector<StepTime> t = timer_->times;
    const cuda::CycleData<float>& d = profiled_;
    for (StepTime& s : t) s.bytes_per_launch = compulsory_bytes(s.step, d);
    return t;
  }

 private:
  // The memory traffic a step cannot avoid: each array it reads or writes once, the gathered
  // positions once per use (docs/performance.md). Modelled for the two steps that dominate.
  double compulsory_bytes(const std::string& step, const cuda::CycleData<float>& d) const {
    const double v3 = sizeof(Vec3f), u32 = 4, f32 = 4;
    if (step == "integrate")
      return double(d.nodes) *
                 (4 * v3 + 2 + u32 + (d.trap_groups ? v3 : 0) + (d.external ? v3 : 0)) +
             double(d.members) * v3 + double(d.spring_entries) * (u32 + 2 * f32 + v3);
    if (step == "contacts") {
      std::vector<std::uint32_t> rows(d.members);
      if (d.members) {
        check(cudaMemcpyAsync(rows.data(), d.row_count, d.members * u32, cudaMemcpyDeviceToHost,
                              stream_),
              "row lengths");
        check(cudaStreamSynchronize(stream_), "row lengths");
      }
      double entries = 0;
      for (std::uint32_t r : rows) entries += r;
      return double(d.members) * (2 * u32 + 2 * v3) + entries * (u32 + f32 + v3);
    }
    return 0;
  }

  void replay(cudaGraphExec_t& graph, const cuda::CycleData<float>& d, int parity, int cycles) {
    if (!graph) {
      cudaGraph_t g;
      check(cudaStreamBeginCapture(stream_, cudaStreamCaptureModeThreadLocal), "capture");
      CudaExec exec{stream_, max_blocks_};
      for (int c = 0; c < cycles; ++c) cuda::record_cycle(exec, d, (parity + c) & 1);
      check(cudaStreamEndCapture(stream_, &g), "capture");
      const cudaError_t e = cudaGraphInstantiate(&graph, g, 0);
      cudaGraphDestroy(g);
      check(e, "cudaGraphInstantiate");
    }
    check(cudaGraphLaunch(graph, stream_), "cudaGraphLaunch");
  }

  void forget_graphs() {
    for (cudaGraphExec_t* g : {&block_[0], &block_[1], &single_[0], &single_[1]})
      if (*g) {
        cudaGraphExecDestroy(*g);
        *g = nullptr;
      }
  }

  cudaStream_t stream_ = nullptr;
  unsigned max_blocks_ = 0;
  std::unique_ptr<StepTimer> timer_;
  cuda::CycleData<float> recorded_for_, profiled_;
  cudaGraphExec_t block_[2] = {}, single_[2] = {};  // by the parity they start at
};

}  // namespace

std::string cuda_unavailable() {
  int count = 0;
  const cudaError_t e = cudaGetDeviceCount(&count);
  if (e == cudaErrorInsufficientDriver)
    return "no CUDA device: no NVIDIA driver here, or one too old for CUDA " +
           std::to_string(CUDART_VERSION / 1000);
  if (e == cudaErrorNoDevice || (e == cudaSuccess && count == 0))
    return "no CUDA device: the driver finds none";
  if (e != cudaSuccess) return std::string("no CUDA device: ") + cudaGetErrorString(e);
  return "";
}

std::string cuda_device_name() {
  if (const std::string why = cuda_unavailable(); !why.empty()) return why;
  int dev = 0;
  cudaDeviceProp p{};
  if (cudaGetDevice(&dev) != cudaSuccess || cudaGetDeviceProperties(&p, dev) != cudaSuccess)
    return "unknown CUDA device";
  return p.name;
}

double cuda_peak_bandwidth() {
  int dev = 0, khz = 0, bits = 0;
  if (!cuda_unavailable().empty() || cudaGetDevice(&dev) != cudaSuccess ||
      cudaDeviceGetAttribute(&khz, cudaDevAttrMemoryClockRate, dev) != cudaSuccess ||
      cudaDeviceGetAttribute(&bits, cudaDevAttrGlobalMemoryBusWidth, dev) != cudaSuccess)
    return 0;
  return 2.0 * double(khz) * 1e3 * double(bits) / 8.0;  // double data rate
}

std::unique_ptr<Backend> make_cuda_backend(double skin) {
  if (const std::string why = cuda_unavailable(); !why.empty())
    throw ParameterError(why + "; use --backend cpu");
  return std::make_unique<cuda::ResidentBackend<float, CudaDevice>>(CudaDevice{}, "cuda", skin);
}

}  // namespace tsg
