// ImGui without a window, for tsg render's pictures: a context of its own whose draw list the
// OpenGL 3 backend draws into the bound framebuffer (the headless context's), with the font
// sized for the picture (ImGui's own, 13 px in a picture up to 720 rows high, more in larger
// ones, so that the labels read on a projector too).
#pragma once

#include <imgui.h>

namespace tsg {

class PictureOverlay {
 public:
  // Needs a current OpenGL 4.1 context; throws std::runtime_error if ImGui's backend fails.
  PictureOverlay(int width, int height);
  ~PictureOverlay();
  PictureOverlay(const PictureOverlay&) = delete;
  PictureOverlay& operator=(const PictureOverlay&) = delete;

  ImDrawList& begin();  // a new frame: what is drawn into this list goes over the picture
  void end();           // draws it

 private:
  ImGuiContext* context_ = nullptr;
  ImGuiContext* previous_ = nullptr;
  int width_, height_;
};

}  // namespace tsg
