// The 4x4 matrices the renderer takes (view, projection), column-major as OpenGL takes them.
#pragma once

#include <array>

namespace tsg {

using Mat4 = std::array<float, 16>;

}  // namespace tsg
