// The cuda backend: the whole state resident on one GPU, every step of the cycle a kernel, the
// cycle replayed from a CUDA graph (backends/cuda/: the kernel bodies, the cycle, the resident
// state shared with the host tests). Built when CMake finds nvcc (TSG_HAVE_CUDA).
#pragma once

#include <memory>
#include <string>

#include "core/backend.h"

namespace tsg {

// Why no CUDA device can be used here ("" when one can): no driver, no device, or an error.
std::string cuda_unavailable();

// Float, like cpu. Throws ParameterError when no device is usable ("no CUDA device: <why>; use
// --backend cpu"). skin: the neighbour-list skin (diameters), as for cpu.
std::unique_ptr<Backend> make_cuda_backend(double skin);

// Name of the device the backend runs on (for reports), or the reason none can be used.
std::string cuda_device_name();

// The device's peak memory bandwidth in bytes/s from its memory clock and bus width (0 if none).
double cuda_peak_bandwidth();

}  // namespace tsg
