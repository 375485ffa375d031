// The backend a front-end asked for, as the session takes it: an instance, or a factory of them.
#pragma once

#include <string>

#include "core/backend.h"
#include "scene/scene.h"

namespace tsg {

// The named backend (empty: the scene's) with the scene's thread count. Throws ParameterError
// naming an unknown backend on the first call.
BackendFactory scene_backend(const Scene& scene, const std::string& name);

}  // namespace tsg
