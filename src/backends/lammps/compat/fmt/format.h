// Just enough of fmt for Debian 12's LAMMPS headers to parse. Debian's liblammps-dev headers
// (20220106) include "fmt/format.h" and name fmt::make_args_checked, which libfmt 9 removed (and
// Debian ships no fmt headers for LAMMPS). The lammps backend never calls LAMMPS's fmt-based
// utilities (Error::all, utils::logmesg): these declarations are only parsed, never called, so
// nothing here needs to match the library's fmt ABI.
#pragma once

#include <string_view>

namespace fmt {

using string_view = std::string_view;
struct format_args {};
template <class... Args, class S>
format_args make_args_checked(const S& format, const Args&... args);  // declared, never defined

}  // namespace fmt
