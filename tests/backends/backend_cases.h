// The backends every backend test body runs on: each one the registry has, plus the cpu code in
// double precision and on one thread (to separate algorithm errors from float rounding).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "backends/cpu.h"
#include "backends/registry.h"

namespace tsg::test {

struct BackendCase {
  std::string label;
  std::function<std::unique_ptr<Backend>()> make;
};

inline std::vector<BackendCase> all_backends() {
  std::vector<BackendCase> cases;
  for (const std::string& name : backend_names())
    cases.push_back({name, [name] { return make_backend(name); }});
  cases.push_back({"cpu_double", [] { return make_cpu_backend<double>(); }});
  cases.push_back({"cpu_1_thread", [] { return make_cpu_backend<float>(1); }});
  return cases;
}

inline std::vector<BackendCase> backends_except_reference() {
  std::vector<BackendCase> cases = all_backends();
  cases.erase(cases.begin());
  return cases;
}

inline std::string case_name(const testing::TestParamInfo<BackendCase>& info) {
  return info.param.label;
}

}  // namespace tsg::test

namespace tsg::test {
inline void PrintTo(const BackendCase& c, std::ostream* os) { *os << c.label; }
}  // namespace tsg::test
