// Command-line flags generated from a parameter table (core/parameters.h): one flag per field,
// named as the scene key (--k_pp) and with dashes (--k-pp), its unit, valid range and default in
// --help. The mechanics jobs take a filament's parameters this way.
#pragma once

#include <CLI/CLI.hpp>

#include <algorithm>
#include <string>
#include <type_traits>

#include "core/parameters.h"
#include "core/units.h"
#include "model/tensegrity.h"

namespace tsg {

TSG_MEMBER_ACCESS_BEGIN
// Adds a flag for every number, whole number, string and switch of S's table (vectors and
// lists are for scene files). The values are checked against their ranges when the job runs
// (validate), so that an error names the parameter and its range.
template <class S>
void add_parameter_options(CLI::App* cmd, S& s) {
  const S defaults{};
  for (const Field<S>& f : parameters<S>().fields) {
    std::string dashed = f.key;
    std::replace(dashed.begin(), dashed.end(), '_', '-');
    const std::string names = "--" + dashed + (dashed == f.key ? "" : ",--" + std::string(f.key));
    with_member(f, defaults, [&](const auto& fallback) {
      using T = std::decay_t<decltype(fallback)>;
      std::string help = f.doc;
      help += " (";
      if (*f.unit) help.append(f.unit).append("; ");
      if constexpr (!std::is_same_v<T, bool>) help.append(f.range.text()).append("; ");
      help.append("default ").append(value_text(fallback)).append(")");
      if constexpr (std::is_same_v<T, bool>) {
        cmd->add_flag(names, s.*std::get<bool S::*>(f.member), help);
      } else if constexpr (std::is_arithmetic_v<T> || std::is_same_v<T, std::string>) {
        cmd->add_option(names, s.*std::get<T S::*>(f.member), help);
      }
    });
  }
}
TSG_MEMBER_ACCESS_END

inline void add_object_options(CLI::App* cmd, TensegrityParams& p) {
  add_parameter_options(cmd, p);
}

inline void add_units_option(CLI::App* cmd, std::string& units) {
  cmd->add_option("--units", units, "microtubule or simulation")
      ->check(CLI::IsMember({"microtubule", "simulation"}))
      ->capture_default_str();
}

inline Units units_named(const std::string& name) {
  return name == "microtubule" ? microtubule_units() : Units{};
}

}  // namespace tsg
