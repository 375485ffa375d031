#include "backends/registry.h"

#include "backends/cpu.h"
#include "backends/reference.h"
#include "core/error.h"
#if defined(TSG_HAVE_CUDA)
#include "backends/cuda.h"
#endif
#if defined(TSG_HAVE_LAMMPS)
#include "backends/lammps.h"
#endif

namespace tsg {

std::vector<std::string> backend_names() {
  std::vector<std::string> names{"reference", "cpu"};
#if defined(TSG_HAVE_CUDA)
  names.push_back("cuda");
#endif
#if defined(TSG_HAVE_LAMMPS)
  names.push_back("lammps");
#endif
  return names;
}

std::optional<int> join_ranks() {
#if defined(TSG_HAVE_LAMMPS)
  return lammps_join_ranks();
#else
  return std::nullopt;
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
#if defined(TSG_HAVE_LAMMPS)
  if (name == "lammps") return make_lammps_backend(options.skin);
#else
  if (name == "lammps")
    throw ParameterError(
        "the lammps backend is not in this build: it needs LAMMPS and MPI when CMake configures "
        "(Debian: liblammps-dev, libopenmpi-dev, openmpi-bin; ./tsg installs them from "
        "deps/debian.txt), then a fresh build (rm -rf build/release; ./tsg --help)");
#endif
  std::string known;
  for (const std::string& n : backend_names()) known += (known.empty() ? "" : ", ") + n;
  throw ParameterError("unknown backend '" + std::string(name) + "' (this build has: " + known +
                       ")");
}

}  // namespace tsg
