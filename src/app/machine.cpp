#include "app/machine.h"

#include <omp.h>

#include <chrono>
#include <ctime>
#include <fstream>
#include <string>
#include <thread>

namespace tsg {

namespace {
std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}
}  // namespace

nlohmann::json machine_description() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char when[32];
  std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return {{"cpu", cpu_model()},
          {"hardware_threads", std::thread::hardware_concurrency()},
          {"openmp_max_threads", omp_get_max_threads()},
          {"compiler", "gcc " __VERSION__},
          {"build_type", TSG_BUILD_TYPE},
          {"tsg_version", TSG_VERSION},
          {"date", when}};
}

}  // namespace tsg
