// The backends every backend test body runs on: each one the registry has, plus the cpu code in
// double precision (to separate algorithm errors from float rounding) and on one and on two
// threads (the registry's "cpu" picks one thread for these small scenes by itself), without the
// AVX-512 lanes (the code a processor without them runs), and the
// cuda backend's kernel bodies run on the host (in float and double). A registered backend that
// cannot run on this machine (cuda without a GPU) is listed with the reason, and its tests skip.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "backends/cpu.h"
#include "backends/cuda_host_device.h"
#include "backends/registry.h"

namespace tsg::test {

struct BackendCase {
  std::string label;
  std::function<std::unique_ptr<Backend>()> make;
  std::string unavailable;  // why it cannot run here; empty when it can
};

inline std::vector<BackendCase> all_backends() {
  std::vector<BackendCase> cases;
  for (const std::string& name : backend_names())
    cases.push_back({name, [name] { return make_backend(name); }, backend_unavailable(name)});
  cases.push_back({"cpu_double", [] { return make_cpu_backend<double>(2); }, ""});
  cases.push_back({"cpu_1_thread", [] { return make_cpu_backend<float>(1); }, ""});
  cases.push_back({"cpu_2_threads", [] { return make_cpu_backend<float>(2); }, ""});
  cases.push_back(
      {"cpu_without_lanes", [] { return make_cpu_backend<float>(1, tuned_skin, false); }, ""});
  cases.push_back({"cuda_bodies_on_host", [] { return make_cuda_bodies_on_host<float>(); }, ""});
  cases.push_back(
      {"cuda_bodies_on_host_double", [] { return make_cuda_bodies_on_host<double>(); }, ""});
  return cases;
}

inline std::vector<BackendCase> backends_except_reference() {
  std::vector<BackendCase> cases = all_backends();
  cases.erase(cases.begin());
  return cases;
}

// For SetUp: GTEST_SKIP() << reason when the case cannot run here.
#define TSG_SKIP_IF_UNAVAILABLE(c)                                 \
  do {                                                             \
    if (!(c).unavailable.empty()) GTEST_SKIP() << (c).unavailable; \
  } while (0)

inline std::string case_name(const testing::TestParamInfo<BackendCase>& info) {
  return info.param.label;
}

}  // namespace tsg::test

namespace tsg::test {
inline void PrintTo(const BackendCase& c, std::ostream* os) { *os << c.label; }
}  // namespace tsg::test
