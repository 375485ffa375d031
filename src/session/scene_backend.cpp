#include "session/scene_backend.h"

#include "backends/registry.h"

namespace tsg {

BackendFactory scene_backend(const Scene& scene, const std::string& name) {
  BackendOptions options;
  options.threads = scene.threads;
  return [backend = name.empty() ? scene.backend : name, options] {
    return make_backend(backend, options);
  };
}

}  // namespace tsg
