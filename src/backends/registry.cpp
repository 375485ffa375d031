#include "backends/registry.h"

#include "backends/cpu.h"
#include "backends/reference.h"
#include "core/error.h"

namespace tsg {

std::vector<std::string> backend_names() { return {"reference", "cpu"}; }

std::unique_ptr<Backend> make_backend(std::string_view name, const BackendOptions& options) {
  if (name == "reference") return make_reference_backend();
  if (name == "cpu") return make_cpu_backend<float>(options.threads, options.skin);
  std::string known;
  for (const std::string& n : backend_names()) known += (known.empty() ? "" : ", ") + n;
  throw ParameterError("unknown backend '" + std::string(name) + "' (this build has: " + known +
                       ")");
}

}  // namespace tsg
