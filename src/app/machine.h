// What machine a measurement ran on, for benchmark and report files.
#pragma once

#include <nlohmann/json.hpp>

namespace tsg {

// cpu model, cores, OpenMP threads, compiler, build type, UTC time.
nlohmann::json machine_description();

}  // namespace tsg
