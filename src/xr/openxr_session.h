// The OpenXR side of `tsg vr` (docs/vr.md): instance, head-mounted system, session with the
// OpenGL (GLX) binding, one swapchain per eye (colour, and depth where
// XR_KHR_composition_layer_depth is offered), the STAGE space (LOCAL without one), the
// controllers' actions and XR_EXT_hand_tracking's trackers. It follows the specification's
// frame loop: events drained every frame, the session begun on READY and ended on STOPPING,
// xrWaitFrame / xrBeginFrame / xrEndFrame every frame while it runs (no layers when the runtime
// says not to render). A lost session or instance throws SessionLost: the caller destroys this and
// makes a new one when the runtime is back.
#pragma once

#include <openxr/openxr.h>

#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/pose.h"
#include "interact/tracking.h"
#include "xr/controls.h"
#include "xr/stereo.h"

namespace tsg {

// Nothing to run on: no runtime (the message names XR_RUNTIME_JSON, the active runtime file and
// what to install), or the runtime lacks OpenGL.
struct OpenXrUnavailable : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// The runtime is there but no headset (XR_ERROR_FORM_FACTOR_UNAVAILABLE): try again later.
struct NoHeadset : OpenXrUnavailable {
  using OpenXrUnavailable::OpenXrUnavailable;
};
// The session or instance was lost (LOSS_PENDING, XR_ERROR_SESSION_LOST, ..._INSTANCE_LOST).
struct SessionLost : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// Any other failed call: "xrFunction: XR_ERROR_...".
struct OpenXrError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The OpenGL context to render with, from the window (GLX handles as void* / unsigned long so
// that this header needs no X11).
struct GlxContext {
  void* display = nullptr;
  unsigned long visual_id = 0;
  void* fb_config = nullptr;
  unsigned long drawable = 0;
  void* context = nullptr;
};

struct XrSetup {
  bool hand_tracking = true;  // ask for XR_EXT_hand_tracking where offered
  bool depth = true;          // submit depth where XR_KHR_composition_layer_depth is offered
};

struct EyeView {
  Pose pose;  // in the base space (room)
  Fov fov;
};

struct ControllerInput {
  std::optional<Pose> aim, grip;  // room poses, when tracked
  float grab = 0, squeeze = 0;
  bool menu_pressed = false;  // went down since the last sync
};

struct QuadLayer {
  Pose pose;  // room
  double width_m = 0, height_m = 0;
};

struct HandJoints {
  bool active = false;
  XrHandJointLocationEXT joints[XR_HAND_JOINT_COUNT_EXT]{};
};

class OpenXrSession {
 public:
  // Throws OpenXrUnavailable (no runtime, no OpenGL), NoHeadset, OpenXrError.
  OpenXrSession(const GlxContext& gl, const XrSetup& setup);
  ~OpenXrSession();
  OpenXrSession(const OpenXrSession&) = delete;
  OpenXrSession& operator=(const OpenXrSession&) = delete;

  std::string runtime() const { return runtime_; }  // name and version
  const std::vector<std::string>& extensions() const { return extensions_; }
  bool hand_tracking() const { return hand_trackers_[0] != XR_NULL_HANDLE; }
  bool depth() const { return depth_; }
  std::string base_space() const { return stage_ ? "STAGE" : "LOCAL"; }
  int eye_width() const { return width_; }
  int eye_height() const { return height_; }
  // The profiles whose suggested bindings the runtime took.
  const std::vector<std::string>& profiles() const { return profiles_; }
  std::string current_profile(Hand hand) const;

  // Drains the event queue (begins and ends the session as its state asks); `events` gets a
  // line for each state change and profile change. Returns false when the runtime asked to
  // leave (EXITING). Throws SessionLost on LOSS_PENDING.
  bool poll(std::vector<std::string>& events);
  bool running() const { return running_; }

  struct Frame {
    XrTime display_time = 0;
    double period_s = 0;
    bool should_render = false;
  };
  Frame begin_frame();  // xrWaitFrame and xrBeginFrame, only while running
  std::optional<std::array<EyeView, 2>> views(XrTime time);
  // The eye's next swapchain images (OpenGL texture names; depth 0 without depth).
  std::pair<unsigned, unsigned> acquire(int eye);
  void release(int eye);
  // The panel's quad layer: its swapchain (made on first use), the next image to draw into.
  unsigned acquire_quad(int width, int height);
  void release_quad();
  // Submits the projection layer of `drawn` views (none: zero layers) and, when given and its
  // swapchain has an image, the quad layer in front of it.
  void end_frame(const Frame& frame, const std::optional<std::array<EyeView, 2>>& drawn,
                 double near_m, double far_m, const std::optional<QuadLayer>& quad = {});

  void sync_actions();
  ControllerInput controller(Hand hand, XrTime time);
  std::optional<HandJoints> hand_joints(Hand hand, XrTime time);  // without hand tracking: none
  std::optional<Pose> head(XrTime time);
  // Vibrates the hand's controller for `duration_ns` (amplitude 0: stops it if it vibrates).
  void vibrate(Hand hand, const Vibration& v, XrDuration duration_ns);

 private:
  void create_instance(const XrSetup& setup);
  void create_session(const GlxContext& gl);
  void create_swapchains();
  void create_actions();
  struct Chain;
  Chain make_chain(std::int64_t format, XrSwapchainUsageFlags usage, int width, int height);
  unsigned next_image(Chain& chain);
  void release_image(Chain& chain);
  std::optional<Pose> locate(XrSpace space, XrTime time);

  XrInstance instance_ = XR_NULL_HANDLE;
  XrSystemId system_ = XR_NULL_SYSTEM_ID;
  ::XrSession session_ = XR_NULL_HANDLE;
  XrSpace base_ = XR_NULL_HANDLE, view_space_ = XR_NULL_HANDLE;
  bool stage_ = false, depth_ = false, running_ = false;
  XrSessionState state_ = XR_SESSION_STATE_UNKNOWN;
  std::string runtime_;
  std::vector<std::string> extensions_, profiles_;
  int width_ = 0, height_ = 0;
  XrEnvironmentBlendMode blend_ = XR_ENVIRONMENT_BLEND_MODE_OPAQUE;
  struct Chain {
    XrSwapchain handle = XR_NULL_HANDLE;
    std::vector<unsigned> images;
    std::uint32_t acquired = 0;
  };
  std::array<Chain, 2> colour_{}, depth_chain_{};
  Chain quad_;
  int quad_width_ = 0, quad_height_ = 0;
  bool quad_ready_ = false;  // an image released: the layer can be shown
  std::int64_t colour_format_ = 0;
  XrActionSet action_set_ = XR_NULL_HANDLE;
  std::array<XrAction, vr_controls.size()> actions_{};
  std::array<XrPath, 2> hand_paths_{};
  std::array<XrSpace, 2> aim_spaces_{}, grip_spaces_{};
  std::array<XrHandTrackerEXT, 2> hand_trackers_{};
  std::array<bool, 2> vibrating_{};
  PFN_xrLocateHandJointsEXT locate_hand_joints_ = nullptr;
  PFN_xrDestroyHandTrackerEXT destroy_hand_tracker_ = nullptr;
};

}  // namespace tsg
