// Where a LAMMPS instance prints (its "screen"): LAMMPS reports every run's setup there, and
// stops the process after printing an error. Only its ERROR and WARNING lines reach stderr.
#pragma once

#include <cstdio>

namespace tsg::lammps {

// A stream that LAMMPS owns and closes.
std::FILE* errors_and_warnings_to_stderr();

}  // namespace tsg::lammps
