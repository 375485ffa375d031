// The reference backend: serial, double precision, an edge list of springs applied to both ends,
// and a plain O(N^2) loop over particle pairs. Deliberately simple and obviously right: it is
// the oracle every other backend is tested against. Not for large systems.
#pragma once

#include <memory>

#include "core/backend.h"

namespace tsg {

std::unique_ptr<Backend> make_reference_backend();

}  // namespace tsg
