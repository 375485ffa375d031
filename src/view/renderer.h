// Draws a DrawList with OpenGL 4.1 core into the bound framebuffer: particles as ray-cast sphere
// impostors (one instanced quad each; the fragment shader intersects the eye ray with the sphere
// and writes its true depth, so spheres cut each other correctly), springs (and the viewer's marks)
// as coloured lines. Needs a current context; throws std::runtime_error with the compiler's log if
// a shader fails. It knows no camera: the caller gives the view and projection matrices (the orbit
// camera's, or each eye's of a stereo headset).
#pragma once

#include <cstdint>
#include <string>

#include "view/appearance.h"
#include "view/matrix.h"

namespace tsg {

struct Image;

inline constexpr Rgb background_colour{0.08f, 0.09f, 0.11f};

class Renderer {
 public:
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Clears the viewport (0, 0, width, height) and draws, the eye at the origin of view space.
  void draw(const DrawList& list, const Mat4& view, const Mat4& projection, int width, int height);
  Rgb background = background_colour;  // what draw clears to

 private:
  unsigned sphere_program_ = 0, line_program_ = 0;
  unsigned sphere_vao_ = 0, line_vao_ = 0;
  unsigned sphere_buffer_ = 0, colour_buffer_ = 0, line_buffer_ = 0, line_colour_buffer_ = 0;
};

// The bound framebuffer's pixels, top row first.
Image read_pixels(int width, int height);

// "OpenGL 4.1 (Mesa ...)" style description of the current context.
std::string gl_description();

}  // namespace tsg
