#include "xr/vr_panel.h"

#include <backends/imgui_impl_opengl3.h>
#include <epoxy/gl.h>
#include <imgui.h>

#include <cfloat>
#include <cmath>

namespace tsg {

std::optional<std::array<double, 2>> quad_pixel(const Quad& quad, const Pose& aim, int width,
                                                int height) {
  const Vec3d normal = rotate(quad.pose.orientation, {0, 0, 1});
  const Vec3d direction = rotate(aim.orientation, {0, 0, -1});
  const double facing = dot(direction, normal);
  if (std::abs(facing) < 1e-9) return std::nullopt;
  const double t = dot(quad.pose.position - aim.position, normal) / facing;
  if (t <= 0) return std::nullopt;
  const Vec3d local = rotate(conjugate(quad.pose.orientation),
                             aim.position + direction * t - quad.pose.position);
  const double u = local.x / quad.width_m + 0.5, v = 0.5 - local.y / quad.height_m;
  if (u < 0 || u > 1 || v < 0 || v > 1) return std::nullopt;
  return std::array<double, 2>{u * width, v * height};
}

Quad panel_quad(const std::optional<Pose>& left_grip, double width_m, double height_m) {
  Quad q;
  q.width_m = width_m, q.height_m = height_m;
  if (!left_grip) {
    q.pose.position = {-0.45, 1.4, -0.5};
    q.pose.orientation = yaw_rotation(0.6);  // turned towards a user at the origin
    return q;
  }
  // The grip's turn about the vertical: its forward (-z) flattened onto the floor.
  Vec3d forward = rotate(left_grip->orientation, {0, 0, -1});
  const double yaw = std::atan2(-forward.x, -forward.z);
  q.pose.orientation = yaw_rotation(yaw);
  q.pose.position = left_grip->position + Vec3d{0, 0.15 + height_m / 2, 0};
  return q;
}

VrPanel::VrPanel() {
  IMGUI_CHECKVERSION();
  ImGuiContext* previous = ImGui::GetCurrentContext();
  context_ = ImGui::CreateContext();
  ImGui::SetCurrentContext(context_);
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // nothing written next to the user's files
  io.DisplaySize = ImVec2(float(width_px), float(height_px));
  ImGui::StyleColorsDark();
  ImGui_ImplOpenGL3_Init("#version 410 core");
  ImGui::SetCurrentContext(previous ? previous : context_);
  glGenFramebuffers(1, &framebuffer_);
}

VrPanel::~VrPanel() {
  glDeleteFramebuffers(1, &framebuffer_);
  ImGui::SetCurrentContext(context_);
  ImGui_ImplOpenGL3_Shutdown();
  ImGui::DestroyContext(context_);
}

bool VrPanel::point(const Quad& quad, const std::optional<Pose>& aim, bool pressed) {
  mouse_ = aim ? quad_pixel(quad, *aim, width_px, height_px) : std::nullopt;
  pressed_ = mouse_ && pressed;
  return mouse_.has_value();
}

void VrPanel::draw(ViewSession& session, unsigned texture, double frame_s) {
  ImGui::SetCurrentContext(context_);
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(float(width_px), float(height_px));
  io.DeltaTime = float(frame_s > 0 ? frame_s : 1 / 90.0);
  io.MousePos = mouse_ ? ImVec2(float((*mouse_)[0]), float((*mouse_)[1]))
                       : ImVec2(-FLT_MAX, -FLT_MAX);
  io.MouseDown[0] = pressed_;
  ImGui_ImplOpenGL3_NewFrame();
  ImGui::NewFrame();
  panel_.draw(session);  // its window 340 x 560 at (10, 10): the texture's size less a margin
  if (mouse_) {          // where the ray points
    ImGui::GetForegroundDrawList()->AddCircleFilled(io.MousePos, 5, IM_COL32(255, 220, 80, 255));
  }
  ImGui::Render();
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture, 0);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, 0);
  glViewport(0, 0, width_px, height_px);
  glClearColor(0.1f, 0.1f, 0.12f, 0.85f);
  glClear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

}  // namespace tsg
