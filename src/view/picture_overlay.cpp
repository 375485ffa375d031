#include "view/picture_overlay.h"

#include <backends/imgui_impl_opengl3.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tsg {

PictureOverlay::PictureOverlay(int width, int height) : width_(width), height_(height) {
  previous_ = ImGui::GetCurrentContext();
  context_ = ImGui::CreateContext();
  ImGui::SetCurrentContext(context_);
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  io.DisplaySize = ImVec2(float(width), float(height));
  ImFontConfig font;
  font.SizePixels = std::max(13.0f, std::round(13.0f * float(height) / 720.0f));
  io.Fonts->AddFontDefault(&font);
  if (!ImGui_ImplOpenGL3_Init("#version 410 core")) {
    ImGui::DestroyContext(context_);
    ImGui::SetCurrentContext(previous_);
    throw std::runtime_error("headless rendering: ImGui's OpenGL 3 backend did not start");
  }
  ImGui::SetCurrentContext(previous_);
}

PictureOverlay::~PictureOverlay() {
  ImGui::SetCurrentContext(context_);
  ImGui_ImplOpenGL3_Shutdown();
  ImGui::DestroyContext(context_);
  ImGui::SetCurrentContext(previous_);
}

ImDrawList& PictureOverlay::begin() {
  previous_ = ImGui::GetCurrentContext();
  ImGui::SetCurrentContext(context_);
  ImGui::GetIO().DeltaTime = 1.0f / 60;
  ImGui::GetIO().DisplaySize = ImVec2(float(width_), float(height_));
  ImGui_ImplOpenGL3_NewFrame();
  ImGui::NewFrame();
  return *ImGui::GetForegroundDrawList();
}

void PictureOverlay::end() {
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  ImGui::SetCurrentContext(previous_);
}

}  // namespace tsg
