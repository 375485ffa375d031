// Errors that reach the user: one clear message naming what is wrong.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace tsg {

// A parameter or input that the engine refuses (names the parameter and the value).
struct ParameterError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// The state became NaN or infinite during a run (names the first bad node and the cycle).
struct NumericalError : std::runtime_error {
  NumericalError(const std::string& what, std::uint64_t cycle, std::uint32_t node)
      : std::runtime_error(what), cycle(cycle), node(node) {}
  std::uint64_t cycle;
  std::uint32_t node;
};

// A number as a message shows it: shortest of fixed or exponent form, 6 significant digits.
inline std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// Refuses a value that is not finite and > 0: "<what> must be finite and > 0, got <v>".
inline void require_positive(const std::string& what, double v) {
  if (!(v > 0) || !(v < HUGE_VAL))
    throw ParameterError(what + " must be finite and > 0, got " + number(v));
}

}  // namespace tsg
