#include "view/viewer.h"

#include <epoxy/gl.h>
// GLFW after epoxy, which provides the OpenGL declarations.
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <deque>

#include "view/image.h"
#include "view/panel.h"
#include "view/renderer.h"

namespace tsg {
namespace {

std::string glfw_error() {
  const char* description = nullptr;
  glfwGetError(&description);
  return description ? description : "unknown error";
}

// Window input, queued for ViewSession unless the panel takes it.
struct Input {
  std::deque<InputEvent> queue;
  double scale_x = 1, scale_y = 1;  // framebuffer pixels per window pixel
  bool pressed = false;
};

Input& input_of(GLFWwindow* w) { return *static_cast<Input*>(glfwGetWindowUserPointer(w)); }

void on_button(GLFWwindow* w, int button, int action, int) {
  Input& in = input_of(w);
  if (button != GLFW_MOUSE_BUTTON_LEFT && button != GLFW_MOUSE_BUTTON_RIGHT) return;
  InputEvent e;
  if (action == GLFW_PRESS) {
    if (ImGui::GetIO().WantCaptureMouse) return;
    double x, y;
    glfwGetCursorPos(w, &x, &y);
    e.type = InputType::press;
    e.x = x * in.scale_x, e.y = y * in.scale_y;
    e.button = button == GLFW_MOUSE_BUTTON_LEFT ? MouseButton::left : MouseButton::right;
    in.pressed = true;
  } else {
    if (!in.pressed) return;
    e.type = InputType::release;
    in.pressed = false;
  }
  in.queue.push_back(e);
}

void on_cursor(GLFWwindow* w, double x, double y) {
  Input& in = input_of(w);
  if (!in.pressed) return;
  InputEvent e;
  e.type = InputType::move;
  e.x = x * in.scale_x, e.y = y * in.scale_y;
  in.queue.push_back(e);
}

void on_scroll(GLFWwindow* w, double, double dy) {
  if (ImGui::GetIO().WantCaptureMouse) return;
  InputEvent e;
  e.type = InputType::scroll;
  e.x = dy;
  input_of(w).queue.push_back(e);
}

void on_key(GLFWwindow* w, int key, int, int action, int) {
  if (action != GLFW_PRESS || ImGui::GetIO().WantCaptureKeyboard) return;
  InputEvent e;
  e.type = InputType::key;
  if (key >= GLFW_KEY_A && key <= GLFW_KEY_Z)
    e.key = char('a' + (key - GLFW_KEY_A));
  else if (key >= GLFW_KEY_0 && key <= GLFW_KEY_9)
    e.key = char('0' + (key - GLFW_KEY_0));
  else if (key == GLFW_KEY_SPACE)
    e.key = ' ';
  else if (key == GLFW_KEY_ESCAPE)
    glfwSetWindowShouldClose(w, GLFW_TRUE);
  if (e.key) input_of(w).queue.push_back(e);
}

// GLFW and the window, released in the right order whatever happens.
struct Window {
  GLFWwindow* window = nullptr;
  bool imgui = false;
  ~Window() {
    if (imgui) {
      ImGui_ImplOpenGL3_Shutdown();
      ImGui_ImplGlfw_Shutdown();
      ImGui::DestroyContext();
    }
    if (window) glfwDestroyWindow(window);
    glfwTerminate();
  }
};

}  // namespace

ViewerResult run_viewer(const Scene& scene, const ViewerOptions& options) {
  const char* display = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if ((!display || !*display) && (!wayland || !*wayland))
    throw DisplayError(
        "no display (DISPLAY is not set): the viewer needs a window; "
        "render pictures without one with: tsg render SCENE --out DIR");
  if (!glfwInit())
    throw DisplayError("cannot open the display " + std::string(display ? display : "") + ": " +
                       glfw_error() + "; render without one with: tsg render SCENE --out DIR");
  Window w;
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 1);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  const std::string title = "tsg view " + scene.file.filename().string();
  w.window = glfwCreateWindow(options.width, options.height, title.c_str(), nullptr, nullptr);
  if (!w.window)
    throw DisplayError("no OpenGL 4.1 core context on this display (" + glfw_error() +
                       "); the viewer needs OpenGL 4.1 or newer (Mesa's llvmpipe has it)");
  glfwMakeContextCurrent(w.window);
  glfwSwapInterval(options.frames ? 0 : 1);  // scripted runs as fast as they can

  Input input;
  glfwSetWindowUserPointer(w.window, &input);
  glfwSetMouseButtonCallback(w.window, on_button);
  glfwSetScrollCallback(w.window, on_scroll);
  glfwSetKeyCallback(w.window, on_key);
  glfwSetCursorPosCallback(w.window, on_cursor);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;          // no imgui.ini left behind
  ImGui_ImplGlfw_InitForOpenGL(w.window, true);  // chains to the callbacks above
  ImGui_ImplOpenGL3_Init("#version 410 core");
  w.imgui = true;

  Renderer renderer;
  // Scripted (--frames): whole frames, so that the events and the screenshot land on the same
  // cycles every time; otherwise the wall clock paces the simulation and the hands.
  const SteadyClock wall;
  FrameClock frames(frame_rate_hz(scene, options.settings));
  const Clock& clock = options.frames ? static_cast<const Clock&>(frames) : wall;
  ViewSettings settings = options.settings;
  settings.keep_frame_rate = !options.frames;
  ViewSession session(scene, settings, clock);
  Panel panel;
  std::size_t next_event = 0;
  ViewerResult result;
  const auto t0 = std::chrono::steady_clock::now();
  auto last = t0;
  double frame_seconds = 0;
  for (;;) {
    const bool failed = !session.failure.empty();
    session.begin_frame();
    if (!failed && !session.failure.empty())
      std::fprintf(stderr, "tsg view: the simulation failed: %s\n", session.failure.c_str());
    if (glfwWindowShouldClose(w.window) || (options.frames && session.frame() >= *options.frames))
      break;
    glfwPollEvents();
    int fw, fh, ww, wh;
    glfwGetFramebufferSize(w.window, &fw, &fh);
    glfwGetWindowSize(w.window, &ww, &wh);
    input.scale_x = ww > 0 ? double(fw) / ww : 1;
    input.scale_y = wh > 0 ? double(fh) / wh : 1;
    auto handle = [&](const InputEvent& e) {
      if (e.type == InputType::key && e.key == 'p')
        panel.screenshot_requested = true;
      else
        session.handle(e, fw, fh);
    };
    for (;
         next_event < options.events.size() && options.events[next_event].frame <= session.frame();
         ++next_event)
      handle(options.events[next_event]);
    for (; !input.queue.empty(); input.queue.pop_front()) handle(input.queue.front());

    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    panel.draw(session);
    panel.draw_overlay(session, frame_seconds, ww, wh);
    ImGui::Render();

    const DrawList list = session.draw_list();
    const bool last_frame = options.frames && session.frame() + 1 >= *options.frames;
    if (last_frame) {
      result.state = session.state();
      result.cycle = session.cycle();
      result.camera = session.camera;
      result.width = fw, result.height = fh;
      result.panel = panel.layout();
      result.grabbed = session.grabbed();
    }
    frames.next();
    session.end_frame();  // the simulation runs on while this frame is drawn

    renderer.draw(list, view_matrix(session.camera),
                  projection_matrix(session.camera, double(fw) / std::max(fh, 1)), fw, fh);
    if (panel.screenshot_requested || (last_frame && !options.screenshot.empty())) {
      const std::string path = last_frame && !options.screenshot.empty()
                                   ? options.screenshot
                                   : session.output_path("screenshot", ".png");
      write_png(path, read_pixels(fw, fh));
      panel.message = "screenshot " + path;
      panel.screenshot_requested = false;
    }
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    glfwSwapBuffers(w.window);
    const auto now = std::chrono::steady_clock::now();
    frame_seconds = std::chrono::duration<double>(now - last).count();
    last = now;
  }
  session.stop_recording();
  result.frames = session.frame();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace tsg
