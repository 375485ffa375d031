#include "xr/vr_run.h"

#include <epoxy/gl.h>
#include <epoxy/glx.h>
// GLFW after epoxy, which provides the OpenGL declarations.
#include <GLFW/glfw3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <thread>

#include "core/error.h"
#include "interact/haptic_device.h"
#include "session/clock.h"
#include "session/scene_backend.h"
#include "view/appearance.h"
#include "view/image.h"
#include "view/renderer.h"
#include "view/view_session.h"
#include "view/viewer.h"
#include "xr/frame_budget.h"
#include "xr/hand_tracking.h"
#include "xr/headset_hands.h"
#include "xr/openxr_session.h"
#include "xr/vr_panel.h"

namespace tsg {
namespace {

using Steady = std::chrono::steady_clock;
double ms_since(Steady::time_point t0, Steady::time_point t1) {
  return std::chrono::duration<double, std::milli>(t1 - t0).count();
}

constexpr double near_m = 0.02, far_m = 100;  // the eyes' depth range, room metres

Percentiles summarise(std::vector<double> v) {
  Percentiles p;
  p.count = v.size();
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  double sum = 0;
  for (double x : v) sum += x;
  p.mean = sum / double(v.size());
  p.p99 = v[std::min(v.size() - 1, std::size_t(std::ceil(0.99 * double(v.size()))) - 1)];
  p.max = v.back();
  return p;
}

// A GLFW window (hidden unless it mirrors) whose GLX context the session renders with.
struct Window {
  GLFWwindow* window = nullptr;
  Window(bool visible, int width, int height) {
    const char* display = std::getenv("DISPLAY");
    if (!display || !*display)
      throw DisplayError(
          "no display (DISPLAY is not set): OpenXR's OpenGL binding needs an X display (GLX)");
    if (!glfwInit()) throw DisplayError(std::string("cannot open the display ") + display);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 1);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_CONTEXT_CREATION_API, GLFW_NATIVE_CONTEXT_API);  // GLX
    glfwWindowHint(GLFW_VISIBLE, visible ? GLFW_TRUE : GLFW_FALSE);
    window = glfwCreateWindow(width, height, "tsg vr (left eye)", nullptr, nullptr);
    if (!window) {
      glfwTerminate();
      throw DisplayError("no OpenGL 4.1 core context (GLX) on the display " + std::string(display));
    }
    glfwMakeContextCurrent(window);
    glfwSwapInterval(0);  // the runtime paces the frames
  }
  ~Window() {
    glfwDestroyWindow(window);
    glfwTerminate();
  }
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  // The current GLX context, its drawable and frame buffer configuration.
  GlxContext glx() const {
    GlxContext c;
    Display* d = glXGetCurrentDisplay();
    const GLXContext context = glXGetCurrentContext();
    int id = 0;
    glXQueryContext(d, context, GLX_FBCONFIG_ID, &id);
    const int wanted[] = {GLX_FBCONFIG_ID, id, None};
    int n = 0;
    GLXFBConfig* configs = glXChooseFBConfig(d, DefaultScreen(d), wanted, &n);
    if (n > 0) {
      c.fb_config = configs[0];
      if (XVisualInfo* visual = glXGetVisualFromFBConfig(d, configs[0])) {
        c.visual_id = visual->visualid;
        XFree(visual);
      }
    }
    if (configs) XFree(configs);
    c.display = d;
    c.drawable = glXGetCurrentDrawable();
    c.context = context;
    return c;
  }
};

// The framebuffer each eye is drawn into: the swapchain's colour texture, and its depth
// texture or our own depth buffer.
class EyeTarget {
 public:
  EyeTarget() { glGenFramebuffers(1, &fbo_); }
  ~EyeTarget() {
    glDeleteFramebuffers(1, &fbo_);
    if (depth_) glDeleteRenderbuffers(1, &depth_);
  }
  EyeTarget(const EyeTarget&) = delete;
  EyeTarget& operator=(const EyeTarget&) = delete;
  void bind(unsigned colour, unsigned depth_texture, int w, int h) {
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, colour, 0);
    if (depth_texture) {
      glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, depth_texture, 0);
    } else {
      if (!depth_ || w != w_ || h != h_) {
        if (!depth_) glGenRenderbuffers(1, &depth_);
        glBindRenderbuffer(GL_RENDERBUFFER, depth_);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
        w_ = w, h_ = h;
      }
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
    }
  }
  unsigned framebuffer() const { return fbo_; }

 private:
  unsigned fbo_ = 0, depth_ = 0;
  int w_ = 0, h_ = 0;
};

RoomPlacement first_placement(const Scene& scene, const std::string& scale) {
  std::vector<Vec3d> particles;
  const Nodes& n = scene.system.nodes;
  for (std::size_t i = 0; i < n.size(); ++i)
    if (n.kind[i] == NodeKind::particle) particles.push_back(n.position[i]);
  if (scale == "fit") return fitted_placement(particles);
  if (scale == "hands") return hands_placement(scene.hands.hand);
  char* end = nullptr;
  const double s = std::strtod(scale.c_str(), &end);
  if (scale.empty() || *end || !(std::isfinite(s) && s > 0))
    throw ParameterError(
        "--scale must be fit, hands or a magnification > 0 (room metres per "
        "real metre, e.g. 4e5), got '" +
        scale + "'");
  return magnified_placement(particles, s, scene.units.diameter_m);
}

Vec3d centre_of(const NodeState& state, const Nodes& nodes, std::size_t count) {
  Vec3d sum{};
  std::size_t n = 0;
  for (std::size_t i = 0; i < std::min(count, nodes.size()); ++i)
    if (nodes.kind[i] == NodeKind::particle) sum += state.position[i], ++n;
  return n ? sum * (1.0 / double(n)) : sum;
}

}  // namespace

VrReport run_vr(const Scene& scene_in, const VrOptions& o,
                const std::function<void(const std::string&)>& say) {
  VrReport report;
  const auto event = [&](const std::string& e) {
    report.events.push_back(e);
    say(e);
  };
  Scene scene = scene_in;
  RoomPlacement placement = first_placement(scene, o.scale);
  const bool headset_hands = o.hands == "openxr" || o.hands == "controllers";
  std::unique_ptr<TrackingSource> source;
  HeadsetHands* headset = nullptr;
  if (headset_hands) {
    auto h = std::make_unique<HeadsetHands>(placement);
    headset = h.get();
    source = std::move(h);
    // The hands' tracking space is the placement's at the start (xr/hand_tracking.h).
    scene.hands.hand.scale = 1 / placement.metres_per_unit;
    scene.hands.hand.origin = {};
  } else {
    const std::string recording = "recording:";
    source = open_tracking_source(o.hands.rfind(recording, 0) == 0
                                      ? o.hands.substr(recording.size())
                                  : o.hands.rfind("procedural:", 0) == 0 ? o.hands
                                                                         : "");
    if (!source)
      throw ParameterError(
          "--hands must be openxr, controllers, recording:FILE or "
          "procedural:NAME, got '" +
          o.hands + "'");
  }
  // The scene's hands pace: cycles_per_frame cycles per 1 / frame_rate of display time.
  ViewSettings settings;
  settings.backend = o.backend;
  settings.haptic_device = o.haptic_device;
  settings.cycles_per_frame = o.cycles_per_frame.value_or(scene.hands.cycles_per_frame);
  settings.frame_rate_hz = scene.hands.frame_rate_hz;
  settings.wait_for_batch = false;
  settings.out_dir = o.out_dir;

  Window window(o.mirror, 960, 540);
  const GlxContext glx = window.glx();
  Renderer renderer;
  std::array<EyeTarget, 2> eyes;
  VrPanel panel;
  std::array<Image, 2> eye_images;  // the last frame's, for the screenshot

  ManualClock clock;
  CycleBudget budget(1 / 90.0);
  std::unique_ptr<ViewSession> session;  // made at the first frame, once the hands are seen
  Steady::time_point sampled{}, in_flight_sampled{};
  std::vector<double> frame_ms, render_ms, hands_ms, haptic_ms;
  report.held = {0, 0};
  double clock_offset_s = 0, last_clock_s = 0;
  bool have_time = false;
  std::array<bool, 2> hand_tracked{false, false};
  Grips grips_before;

  const auto finished = [&] { return o.frames && report.frames >= *o.frames; };
  bool leave = false;
  bool first_session = true;
  while (!leave && !finished()) {
    std::unique_ptr<OpenXrSession> xr;
    try {
      xr = std::make_unique<OpenXrSession>(glx, XrSetup{o.hands == "openxr", o.depth});
    } catch (const NoHeadset& e) {
      event(std::string(e.what()) + "; trying again");
      std::this_thread::sleep_for(std::chrono::duration<double>(o.retry_s));
      continue;
    } catch (const OpenXrUnavailable&) {
      if (first_session) throw;
      std::this_thread::sleep_for(std::chrono::duration<double>(o.retry_s));
      continue;
    }
    if (!first_session) event("the OpenXR session is back");
    first_session = false;
    ++report.sessions;
    report.runtime = xr->runtime();
    report.extensions = xr->extensions();
    report.profiles = xr->profiles();
    report.base_space = xr->base_space();
    report.eye_width = xr->eye_width(), report.eye_height = xr->eye_height();
    const bool tracked_hands = headset_hands && xr->hand_tracking();
    report.hands = !headset_hands  ? o.hands
                   : tracked_hands ? "openxr hand tracking"
                                   : "controllers (pointer hands)";
    if (o.hands == "openxr" && !tracked_hands)
      event("the runtime has no XR_EXT_hand_tracking: the controllers drive pointer hands");
    if (o.depth && !xr->depth())
      event("the runtime takes no depth (XR_KHR_composition_layer_depth): colour only");
    bool have_first_time = false;
    std::optional<Steady::time_point> last_wait;
    try {
      std::vector<std::string> events;
      while (!finished()) {
        events.clear();
        const bool stay = xr->poll(events);
        for (const std::string& e : events) event(e);
        if (!stay) {
          leave = true;
          break;
        }
        if (!xr->running()) {
          std::this_thread::sleep_for(std::chrono::milliseconds(5));
          continue;
        }
        const OpenXrSession::Frame frame = xr->begin_frame();
        const Steady::time_point woke = Steady::now();
        if (last_wait) frame_ms.push_back(ms_since(*last_wait, woke));
        last_wait = woke;
        if (frame.period_s > 0) {
          budget.set_period(frame.period_s);
          report.display_rate_hz = 1 / frame.period_s;
        }
        // The clock: the predicted display time, never going back across sessions.
        const double display_s = double(frame.display_time) * 1e-9;
        if (!have_first_time) {
          clock_offset_s = (have_time ? last_clock_s : 0) - display_s;
          have_first_time = have_time = true;
        }
        last_clock_s = std::max(last_clock_s, display_s + clock_offset_s);
        clock.set(last_clock_s);

        // Input at the display time.
        xr->sync_actions();
        Grips grips_now;
        const std::array<ControllerInput, 2> controllers{
            xr->controller(Hand::left, frame.display_time),
            xr->controller(Hand::right, frame.display_time)};
        const Quad quad = panel_quad(controllers[0].grip, VrPanel::width_m, VrPanel::height_m);
        const bool on_panel = panel.point(quad, controllers[1].aim, controllers[1].grab > 0.5f);
        for (Hand h : {Hand::left, Hand::right}) {
          const std::size_t k = std::size_t(h);
          const ControllerInput& c = controllers[k];
          if (c.grip && c.squeeze > 0.5f) (k ? grips_now.right : grips_now.left) = c.grip->position;
          if (c.menu_pressed && session) {
            const Pose head = xr->head(frame.display_time).value_or(Pose{{0, 1.6, 0}});
            placement = recentred(
                placement,
                centre_of(session->state(), scene.system.nodes, scene.system.nodes.size()), head);
            event("recentred");
          }
          if (!headset) continue;
          if (tracked_hands) {
            const std::optional<HandJoints> j = xr->hand_joints(h, frame.display_time);
            if (j) {
              const TrackedHand t = to_tracked_hand(j->joints, j->active, placement,
                                                    headset->start_metres_per_unit(),
                                                    headset->hand(h).skeleton);
              if (t.tracked || hand_tracked[k]) headset->set(h, t);
              hand_tracked[k] = t.tracked;
            }
          } else if (c.aim) {
            // The pointer hand's index tip 3 cm ahead of the controller along its aim.
            const Vec3d tip = c.aim->position + rotate(c.aim->orientation, Vec3d{0, 0, -0.03});
            // The trigger belongs to the panel while the right ray points at it.
            headset->point(h, placement, tip, c.grab > 0.5f && !(on_panel && h == Hand::right));
          } else {
            headset->lose(h);
          }
        }
        sampled = Steady::now();
        placement = manipulated(placement, grips_before, grips_now);
        grips_before = grips_now;

        // The simulation: take a finished batch, start the next; never wait for one.
        if (!session) {
          session = std::make_unique<ViewSession>(scene, settings, clock, std::move(source));
          session->structure = false;
        }
        if (session->begin_frame()) {
          if (const std::uint64_t cycles = session->last_batch_cycles()) {
            ++report.frames_with_new_state;
            budget.batch_done(cycles, session->last_batch_seconds());
            hands_ms.push_back(ms_since(in_flight_sampled, session->last_batch_end()));
            if (const auto& hf = session->hands_frame()) {
              report.glove_commands += hf->commands_sent;
              for (Hand h : {Hand::left, Hand::right}) {
                const auto& hand = hf->hands[std::size_t(h)];
                if (!hand) continue;
                report.held[std::size_t(h)] = std::max(report.held[std::size_t(h)], hand->held);
                if (!headset) continue;
                const Vibration v = vibration(hand->sites);
                xr->vibrate(h, v, XrDuration(frame.period_s * 1e9));
                if (v.amplitude > 0) {
                  ++report.vibrations;
                  haptic_ms.push_back(ms_since(in_flight_sampled, Steady::now()));
                }
              }
            }
          }
          for (const std::string& e : session->hand_events) event(e);
          session->hand_events.clear();
          if (!session->failure.empty() && report.failure.empty()) {
            report.failure = session->failure;
            event("the simulation failed: " + report.failure + "; it stays paused");
          }
          // The panel changes the idle simulation: drawn only between a batch and the next.
          panel.draw(*session, xr->acquire_quad(VrPanel::width_px, VrPanel::height_px),
                     frame.period_s);
          xr->release_quad();
          session->end_frame(budget.cycles());
          in_flight_sampled = sampled;
          ++report.batches;
        }

        // Both eyes from the last finished snapshot.
        std::optional<std::array<EyeView, 2>> views;
        if (frame.should_render) views = xr->views(frame.display_time);
        if (views) {
          const Steady::time_point r0 = Steady::now();
          const DrawList list = session->draw_list();
          for (int eye = 0; eye < 2; ++eye) {
            const auto [colour, depth] = xr->acquire(eye);
            eyes[eye].bind(colour, depth, xr->eye_width(), xr->eye_height());
            renderer.draw(list, eye_view((*views)[eye].pose, placement),
                          fov_projection((*views)[eye].fov, near_m, far_m), xr->eye_width(),
                          xr->eye_height());
            if (eye == 0 && o.mirror) {
              int w = 0, h = 0;
              glfwGetFramebufferSize(window.window, &w, &h);
              glBindFramebuffer(GL_READ_FRAMEBUFFER, eyes[0].framebuffer());
              glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
              glBlitFramebuffer(0, 0, xr->eye_width(), xr->eye_height(), 0, 0, w, h,
                                GL_COLOR_BUFFER_BIT, GL_LINEAR);
            }
            glFinish();
            if (!o.screenshot.empty() && o.frames && report.frames + 1 == *o.frames)
              eye_images[eye] = read_pixels(xr->eye_width(), xr->eye_height());
            xr->release(eye);
          }
          glBindFramebuffer(GL_FRAMEBUFFER, 0);
          const double took = ms_since(r0, Steady::now());
          render_ms.push_back(took);
          budget.rendered(took * 1e-3);
          ++report.frames_rendered;
        } else {
          ++report.frames_not_rendered;
        }
        xr->end_frame(frame, views, near_m, far_m,
                      QuadLayer{quad.pose, quad.width_m, quad.height_m});
        if (o.mirror) {
          glfwSwapBuffers(window.window);
          glfwPollEvents();
          if (glfwWindowShouldClose(window.window)) leave = true;
        }
        ++report.frames;
        if (leave) break;
      }
    } catch (const SessionLost& e) {
      ++report.sessions_lost;
      event(std::string(e.what()) + "; waiting for the runtime to come back");
      xr.reset();
      std::this_thread::sleep_for(std::chrono::duration<double>(o.retry_s));
    }
  }
  if (session) {
    session->settings().wait_for_batch = true;
    session->begin_frame();  // the batch in flight
    report.cycles = session->cycle();
    report.paused = session->paused;
    if (report.failure.empty()) report.failure = session->failure;
  }
  if (!o.screenshot.empty() && eye_images[0].width > 0) {
    Image both{eye_images[0].width * 2, eye_images[0].height, {}};
    both.rgba.resize(std::size_t(both.width) * both.height * 4);
    for (int eye = 0; eye < 2; ++eye)
      for (int y = 0; y < both.height; ++y)
        std::copy_n(eye_images[eye].pixel(0, y), std::size_t(eye_images[eye].width) * 4,
                    both.rgba.begin() +
                        (std::size_t(y) * both.width + eye * eye_images[0].width) * 4);
    write_png(o.screenshot, both);
  }
  report.simulated_s = last_clock_s;
  report.frame_ms = summarise(frame_ms);
  report.render_ms = summarise(render_ms);
  report.hands_latency_ms = summarise(hands_ms);
  report.haptic_latency_ms = summarise(haptic_ms);
  report.cycles_per_frame = report.frames ? double(report.cycles) / double(report.frames) : 0;
  return report;
}

}  // namespace tsg
