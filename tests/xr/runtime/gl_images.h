// The OpenGL side of the OpenXR test runtime's swapchains: textures made in the caller's current
// context (the app calls the swapchain functions with its context current, as XR_KHR_opengl_enable
// asks), read back for the log's "non-blank" fraction and for the PPM captures. Every function
// leaves the context's bindings and pixel-pack state as it found them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tsg::xr_runtime {

// The formats offered, in order of preference: GL_SRGB8_ALPHA8, GL_RGBA8, GL_DEPTH_COMPONENT24,
// GL_DEPTH_COMPONENT32F.
const std::vector<int64_t>& swapchain_formats();
bool is_color_format(int64_t format);

bool gl_context_current();
std::vector<uint32_t> create_textures(int64_t format, uint32_t width, uint32_t height,
                                      uint32_t mip_count, int count);
void delete_textures(const std::vector<uint32_t>& textures);

// RGBA8 pixels of a rectangle, bottom row first (OpenGL's order).
struct Picture {
  uint32_t width = 0, height = 0;
  std::vector<uint8_t> rgba;
};
Picture read_rect(uint32_t texture, uint32_t texture_width, uint32_t texture_height, int32_t x,
                  int32_t y, uint32_t width, uint32_t height);

// The fraction of pixels that differ from the corner pixel (the background).
double nonblank_fraction(const Picture& picture);

// Both pictures side by side as a binary PPM (P6), top row first; false when it cannot write.
bool write_ppm(const std::string& file, const Picture& left, const Picture& right);

}  // namespace tsg::xr_runtime
