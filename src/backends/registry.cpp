#include "backends/registry.h"

#include "backends/cpu.h"
#include "backends/reference.h"
#include "core/error.h"
#if defined(TSG_HAVE_CUDA)
#include "backends/cuda.h"
#endif

namespace tsg {

std::vector<std::string> backend_names() {
#if defined(TSG_HAVE_CUDA)
  return {"reference", "cpu", "cuda"};
#else
  return {"reference", "cpu"};
#endif
}

std::string backend_unavailable(std::string_view name) {
#if defined(TSG_HAVE_CUDA)
  if (name == "cuda") return cuda_unavailable();
#endif
  (void)name;
  return "";
}

std::unique_ptr<Backend> make_backend(std::string_view name, const BackendOptions& options) {
  if (name == "reference") return make_reference_backend();
  if (name == "cpu") return make_cpu_backend<float>(options.threads, options.skin);
#if defined(TSG_HAVE_CUDA)
  if (name == "cuda") return make_cuda_backend(options.skin);
#endif
  std::string known;
  for (const std::string& n : backend_names()) known += (known.empty() ? "" : ", ") + n;
  throw ParameterError("unknown backend '" + std::string(name) + "' (this build has: " + known +
                       ")");
}

}  // namespace tsg
