#include "backends/cpu.h"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <limits>
#include <new>
#include <numeric>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "backends/cpu_lanes.h"
#include "backends/cuda/resident_backend.h"
#include "backends/host_device.h"

namespace tsg {
namespace {

// Threads for `threads` = 0: all cores, except for small systems, where waking the other
// threads costs more than they save. Where the cost crosses over depends on how waiting
// threads wait (measured on 2 cores, docs/performance.md): spinning (OpenMP's default) pays
// from about 250 nodes, sleeping (OMP_WAIT_POLICY=passive, which the tests and the viewer
// use) only from about 10,000.
int automatic_threads(std::size_t nodes) {
  const char* policy = std::getenv("OMP_WAIT_POLICY");
  const bool passive = policy && (policy[0] == 'p' || policy[0] == 'P');
  return nodes < (passive ? 10000u : 256u) ? 1 : omp_get_max_threads();
}

// cycle.h's executor on the host's cores: each step a loop that OpenMP shares among the threads
// in contiguous blocks (schedule static). Every body writes only its own index's entries; the
// counters of a run are counted per thread and added after the loop; the two steps of the cell
// sort that count with atomic_add run on one thread (the host's atomics are plain). So the bits
// do not depend on the thread count. Two steps are specialised: the neighbour rows are stored
// one after another (list_rows) and the contacts read them so, and where the processor has the
// lanes (float on AVX-512, backends/cpu_lanes.h) the update of a block of sixteen free nodes
// is done on them, with the bits of Integrate's.
template <class R>
class CpuExec {
 public:
  CpuExec(int threads, bool lanes) : requested_(threads), lanes_(lanes) {}

  void prepare(std::size_t nodes, const SpringAdjacency<R>& springs) {
    threads_ = requested_ > 0 ? requested_ : automatic_threads(nodes);
    if constexpr (std::is_same_v<R, float>)
      if (lanes_) slices_ = SpringSlices::build(springs, nodes);
  }

  int threads() const { return threads_; }

  template <class Body>
  void for_each(const char*, std::size_t n, const Body& body) {
    if (!body.active()) return;
    if constexpr (std::is_same_v<Body, cuda::Integrate<float>>)
      if (lanes_) return integrate_on_lanes(n, body);
    if constexpr (std::is_same_v<Body, cuda::CountCells<R>> ||
                  std::is_same_v<Body, cuda::ScatterMembers<R>>)
      return share(body, n);  // they count with atomic_add (cuda/atomics.h): one thread
    if constexpr (std::is_same_v<Body, cuda::ListRow<R>>) return list_rows(n, body);
    if constexpr (std::is_same_v<Body, cuda::Contacts<R>>) return shared(n, reading_rows(body));
    shared(n, body);
  }

  template <class Body>
  void bounds(const char*, std::size_t n, const Body& body, cuda::BuildState<R>* build) {
    if (!body.active()) return;
#pragma omp parallel num_threads(threads_)
    {
      cuda::BuildState<R> mine = *build;
#pragma omp for schedule(static) nowait
      for (std::size_t i = 0; i < n; ++i) cuda::add_to_bounds(mine, body(std::uint32_t(i)));
#pragma omp critical(tsg_cpu_bounds)
      for (int a = 0; a < 3; ++a) {
        build->lo[a] = std::min(build->lo[a], mine.lo[a]);
        build->hi[a] = std::max(build->hi[a], mine.hi[a]);
      }
    }
  }

  template <class Body>
  void exclusive_scan(const char*, std::uint32_t* data, std::size_t n, std::uint32_t*,
                      const Body& body) {
    if (body.active()) std::exclusive_scan(data, data + n, data, 0u);
  }

 private:
  template <class Body>
  void shared(std::size_t n, const Body& body) {
    if (n < 2 || threads_ == 1) return share(body, n);
    counted(body, [&](const Body& b) { share(b, n); });
  }

  // body(i) for i < n, shared among the threads of the parallel region it is called in (if
  // any), the body inlined: a call per index would cost about as much as a short contact row.
  template <class Body>
  [[gnu::flatten]] static void share(const Body& body, std::size_t n) {
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) body(std::uint32_t(i));
  }

  // Runs loop(b) in a parallel region, b a copy of body counting into counters of its thread,
  // which are added to the run's after the loop.
  template <class Body, class Loop>
  void counted(const Body& body, Loop&& loop) {
    if (threads_ == 1) return loop(body);
    cuda::RunCounters& run = *body.d.run;
    const cuda::RunCounters before = run;
#pragma omp parallel num_threads(threads_)
    {
      cuda::RunCounters mine = before;
      Body b = body;
      b.d.run = &mine;
      loop(b);
#pragma omp critical(tsg_cpu_counters)
      {
        run.contacts += mine.contacts - before.contacts;
        run.capped += mine.capped - before.capped;
        run.bad_node = std::min(run.bad_node, mine.bad_node);
        run.max_row = std::max(run.max_row, mine.max_row);
      }
    }
  }

  // Integrate over blocks of sixteen nodes on the lanes: a block of free nodes updated on the
  // lanes, any other block's springs summed on the lanes and its nodes updated by the body.
  void integrate_on_lanes(std::size_t n, const cuda::Integrate<float>& body) {
    constexpr std::uint32_t lanes = SpringSlices::lanes;
    const std::size_t blocks = (n + lanes - 1) / lanes;
    counted(body, [&](const cuda::Integrate<float>& b) {
      const cuda::CycleData<float>& d = b.d;
      const LaneStep in{d.x[b.parity], d.contact,         d.trap, d.external, d.x_build,
                        d.is_particle, d.x[1 - b.parity], d.v,    *d.params,  d.run->cycle,
                        d.build->move2};
      bool rebuild = false;
#pragma omp for schedule(static)
      for (std::size_t s = 0; s < blocks; ++s) {
        const std::uint32_t first = std::uint32_t(s * lanes);
        if (first + lanes <= n && !any_fixed(d.fixed + first)) {
          step_free_slice(in, slices_, s, d.run->bad_node, rebuild);
        } else {
          Vec3f f[lanes];
          add_slice_springs(slices_, s, in.x, n, d.contact, f);
          for (std::uint32_t i = first; i < std::min<std::size_t>(n, first + lanes); ++i)
            b.step(i, f[i - first]);
        }
      }
      if (rebuild) cuda::atomic_set(&d.build->rebuild);
    });
  }

  // ListRow's rows, stored one after another and each in full (the device's rows, a fixed
  // number of entries apart, would waste the caches here): each thread lists a contiguous range
  // of rows into its own buffer, and the buffers are joined in row order. Counts what ListRow
  // counts for the skin's tuning.
  void list_rows(std::size_t members, const cuda::ListRow<R>& body) {
    const ListSource<R> source = cuda::list_source(body.d);
    std::uint32_t* count = body.d.row_count;
    row_start_.resize(members + 1);
    thread_rows_.resize(std::size_t(threads_));
    // An exception must not leave a parallel region (it would end the program): the first is
    // kept, every thread still meets the barriers, and it is thrown after the region.
    std::exception_ptr failed;
    // Linux promises memory it does not have and then kills the process: the rows may take a
    // quarter of the machine's memory (particles piled on one another would want it all).
    static const std::size_t budget = std::size_t(::sysconf(_SC_PHYS_PAGES)) *
                                      std::size_t(::sysconf(_SC_PAGESIZE)) / 4 /
                                      (sizeof(std::uint32_t) + sizeof(R));
    auto keep = [&failed] {
#pragma omp critical(tsg_cpu_list_failed)
      if (!failed) failed = std::current_exception();
    };
    unsigned long long tested = 0;
#pragma omp parallel num_threads(threads_) reduction(+ : tested)
    {
      const std::size_t t = std::size_t(omp_get_thread_num());
      const std::size_t team = std::size_t(omp_get_num_threads());
      const std::size_t k0 = members * t / team, k1 = members * (t + 1) / team;
      Rows& out = thread_rows_[t];
      out.node.clear();
      out.touch.clear();
      const std::size_t mine = budget / team;
      try {
        for (std::size_t k = k0; k < k1; ++k) {
          row_start_[k] = std::uint32_t(out.node.size());  // in the buffer; made global below
          if (out.node.size() > mine) throw std::bad_alloc();
          tested += for_each_listed(source, std::uint32_t(k), [&](std::uint32_t node, R touch) {
            out.node.push_back(node);
            out.touch.push_back(touch);
          });
          count[k] = std::uint32_t(out.node.size()) - row_start_[k];
        }
      } catch (...) {
        keep();
      }
#pragma omp barrier
      std::size_t base = 0;
      for (std::size_t u = 0; u < t; ++u) base += thread_rows_[u].node.size();
#pragma omp single
      {
        std::size_t total = 0;
        for (std::size_t u = 0; u < team; ++u) total += thread_rows_[u].node.size();
        try {
          if (!failed && total > std::numeric_limits<std::uint32_t>::max())
            throw std::bad_alloc();  // more entries than 32-bit row starts can index
          if (!failed) {
            row_node_.resize(total);
            row_touch_.resize(total);
            row_start_[members] = std::uint32_t(total);
          }
        } catch (...) {
          keep();
        }
      }
      if (!failed) {
        for (std::size_t k = k0; k < k1; ++k) row_start_[k] += std::uint32_t(base);
        std::copy(out.node.begin(), out.node.end(), row_node_.begin() + std::ptrdiff_t(base));
        std::copy(out.touch.begin(), out.touch.end(), row_touch_.begin() + std::ptrdiff_t(base));
      }
    }
    if (!body.always && !failed) {
      body.d.build->candidates += tested;
      body.d.build->listed += row_start_[members];
    }
    if (failed) {
      try {
        std::rethrow_exception(failed);
      } catch (const std::bad_alloc&) {
        throw std::runtime_error(
            "cpu backend: the neighbour list does not fit in memory: the particles pile up "
            "within one another's reach (a lattice spacing of 0? a box too small for the "
            "count?); spread them out");
      }
    }
  }

  // The contacts' body reading the rows list_rows stored.
  cuda::Contacts<R> reading_rows(cuda::Contacts<R> body) {
    body.d.row_start = row_start_.data();
    body.d.row_node = row_node_.data();
    body.d.row_touch = row_touch_.data();
    body.d.row_capacity = std::numeric_limits<std::uint32_t>::max();
    return body;
  }

  static bool any_fixed(const std::uint8_t* flags) {
    std::uint64_t w[2];
    std::memcpy(w, flags, sizeof w);
    return (w[0] | w[1]) != 0;
  }

  int requested_, threads_ = 1;
  bool lanes_;
  SpringSlices slices_;  // float on AVX-512 only: the springs sliced for the lanes
  struct Rows {
    std::vector<std::uint32_t> node;
    std::vector<R> touch;
  };
  std::vector<Rows> thread_rows_;  // scratch of list_rows
  // The neighbour rows: row k's entries [row_start_[k], row_start_[k + 1]).
  std::vector<std::uint32_t> row_start_, row_node_;
  std::vector<R> row_touch_;
};

}  // namespace

template <class R>
std::unique_ptr<Backend> make_cpu_backend(int threads, double skin, bool lanes) {
  lanes = lanes && std::is_same_v<R, float> && cpu_lanes_supported();
  HostDevice<CpuExec<R>> device(CpuExec<R>(threads, lanes), lanes ? "host, AVX-512 lanes" : "host");
  const std::uint32_t device_rows = 0;  // none: list_rows stores the rows
  return std::make_unique<cuda::ResidentBackend<R, HostDevice<CpuExec<R>>>>(
      std::move(device), std::is_same_v<R, float> ? "cpu" : "cpu (double)", skin, device_rows);
}

template std::unique_ptr<Backend> make_cpu_backend<float>(int, double, bool);
template std::unique_ptr<Backend> make_cpu_backend<double>(int, double, bool);

}  // namespace tsg
