// An OpenGL 4.1 core context without a window or X server (EGL on Mesa's surfaceless platform,
// llvmpipe when there is no GPU), rendering into an offscreen framebuffer of a fixed size.
#pragma once

#include "view/image.h"

namespace tsg {

class HeadlessContext {
 public:
  // Throws std::runtime_error saying what is missing (EGL, the surfaceless platform, OpenGL 4.1).
  HeadlessContext(int width, int height);
  ~HeadlessContext();
  HeadlessContext(const HeadlessContext&) = delete;
  HeadlessContext& operator=(const HeadlessContext&) = delete;

  Image read() const;   // what was drawn into the framebuffer
  void finish() const;  // waits until drawing is done (for timing)

 private:
  void* display_ = nullptr;
  void* context_ = nullptr;
  unsigned framebuffer_ = 0, colour_ = 0, depth_ = 0;
  int width_, height_;
};

}  // namespace tsg
