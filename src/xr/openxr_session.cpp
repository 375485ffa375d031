#include "xr/openxr_session.h"

// The OpenGL (GLX) binding: the X11 and GLX types before OpenXR's platform header.
#include <epoxy/gl.h>
#include <epoxy/glx.h>
#define XR_USE_PLATFORM_XLIB
#define XR_USE_GRAPHICS_API_OPENGL
#include <openxr/openxr_platform.h>
#include <openxr/openxr_reflection.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>

// OpenXR's structures are written {XR_TYPE_...}: the type set, every other member zero.
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

namespace tsg {
namespace {

// The result's name from the headers' reflection list (xrResultToString needs an instance).
std::string result_name(XrResult r) {
  switch (r) {
#define TSG_XR_RESULT_NAME(name, value) \
  case name: return #name;
    XR_LIST_ENUM_XrResult(TSG_XR_RESULT_NAME)
#undef TSG_XR_RESULT_NAME
            default : return "XrResult " +
                      std::to_string(int(r));
  }
}

// Throws for a failed call: SessionLost for the losses a caller recovers from.
void check(XrResult r, const char* call) {
  if (XR_SUCCEEDED(r)) return;
  const std::string what = std::string(call) + ": " + result_name(r);
  if (r == XR_ERROR_SESSION_LOST || r == XR_ERROR_INSTANCE_LOST) throw SessionLost(what);
  throw OpenXrError(what);
}

// Where the loader looks for the active runtime (OpenXR loader, Linux).
std::string runtime_help() {
  const char* json = std::getenv("XR_RUNTIME_JSON");
  std::string s = std::string("XR_RUNTIME_JSON is ") +
                  (json ? std::string("'") + json + "'" : "unset");
  std::vector<std::string> files{"/etc/xdg/openxr/1/active_runtime.json"};
  if (const char* home = std::getenv("HOME"))
    files.insert(files.begin(), std::string(home) + "/.config/openxr/1/active_runtime.json");
  bool found = false;
  for (const std::string& f : files)
    if (std::filesystem::exists(f)) s += "; the active runtime is " + f, found = true;
  if (!found) s += "; no active runtime file (" + files.front() + " or " + files.back() + ")";
  return s +
         ". Start a runtime (SteamVR, Monado's monado-service) or point XR_RUNTIME_JSON at its "
         "manifest (docs/vr.md)";
}

template <class T>
T get_proc(XrInstance instance, const char* name) {
  PFN_xrVoidFunction f = nullptr;
  check(xrGetInstanceProcAddr(instance, name, &f), name);
  return reinterpret_cast<T>(f);
}

Pose to_pose(const XrPosef& p) {
  return {{p.position.x, p.position.y, p.position.z},
          {p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w}};
}
XrPosef to_xr(const Pose& p) {
  XrPosef out;
  out.position = {float(p.position.x), float(p.position.y), float(p.position.z)};
  out.orientation = {float(p.orientation[0]), float(p.orientation[1]), float(p.orientation[2]),
                     float(p.orientation[3])};
  return out;
}
XrPosef identity_pose() { return to_xr(Pose{}); }

const char* state_name(XrSessionState s) {
  switch (s) {
    case XR_SESSION_STATE_IDLE: return "idle";
    case XR_SESSION_STATE_READY: return "ready";
    case XR_SESSION_STATE_SYNCHRONIZED: return "synchronized";
    case XR_SESSION_STATE_VISIBLE: return "visible";
    case XR_SESSION_STATE_FOCUSED: return "focused";
    case XR_SESSION_STATE_STOPPING: return "stopping";
    case XR_SESSION_STATE_LOSS_PENDING: return "loss pending";
    case XR_SESSION_STATE_EXITING: return "exiting";
    default: return "unknown";
  }
}

}  // namespace

OpenXrSession::OpenXrSession(const GlxContext& gl, const XrSetup& setup) {
  try {
    create_instance(setup);
    create_session(gl);
    create_swapchains();
    create_actions();
  } catch (...) {
    if (instance_ != XR_NULL_HANDLE) xrDestroyInstance(instance_);
    throw;
  }
}

OpenXrSession::~OpenXrSession() {
  // Destroying the instance destroys its children; the swapchains' textures with them.
  if (instance_ != XR_NULL_HANDLE) xrDestroyInstance(instance_);
  instance_ = XR_NULL_HANDLE;
}

void OpenXrSession::create_instance(const XrSetup& setup) {
  std::uint32_t count = 0;
  const XrResult r = xrEnumerateInstanceExtensionProperties(nullptr, 0, &count, nullptr);
  if (r == XR_ERROR_RUNTIME_UNAVAILABLE || r == XR_ERROR_RUNTIME_FAILURE ||
      r == XR_ERROR_INSTANCE_LOST)
    throw OpenXrUnavailable("no OpenXR runtime (" + result_name(r) + "): " + runtime_help());
  check(r, "xrEnumerateInstanceExtensionProperties");
  std::vector<XrExtensionProperties> offered(count, {XR_TYPE_EXTENSION_PROPERTIES});
  check(xrEnumerateInstanceExtensionProperties(nullptr, count, &count, offered.data()),
        "xrEnumerateInstanceExtensionProperties");
  const auto has = [&](const char* name) {
    return std::any_of(offered.begin(), offered.end(), [&](const XrExtensionProperties& e) {
      return std::strcmp(e.extensionName, name) == 0;
    });
  };
  if (!has(XR_KHR_OPENGL_ENABLE_EXTENSION_NAME))
    throw OpenXrUnavailable(
        "the OpenXR runtime offers no OpenGL (XR_KHR_opengl_enable), which tsg vr draws with; " +
        runtime_help());
  std::vector<const char*> wanted{XR_KHR_OPENGL_ENABLE_EXTENSION_NAME};
  if (setup.hand_tracking && has(XR_EXT_HAND_TRACKING_EXTENSION_NAME))
    wanted.push_back(XR_EXT_HAND_TRACKING_EXTENSION_NAME);
  depth_ = setup.depth && has(XR_KHR_COMPOSITION_LAYER_DEPTH_EXTENSION_NAME);
  if (depth_) wanted.push_back(XR_KHR_COMPOSITION_LAYER_DEPTH_EXTENSION_NAME);
  for (const char* e : wanted) extensions_.push_back(e);

  XrInstanceCreateInfo info{XR_TYPE_INSTANCE_CREATE_INFO};
  std::strncpy(info.applicationInfo.applicationName, "tsg vr", XR_MAX_APPLICATION_NAME_SIZE - 1);
  std::strncpy(info.applicationInfo.engineName, "Tensegrity", XR_MAX_ENGINE_NAME_SIZE - 1);
  info.applicationInfo.applicationVersion = 1;
  info.applicationInfo.apiVersion = XR_CURRENT_API_VERSION;
  info.enabledExtensionCount = std::uint32_t(wanted.size());
  info.enabledExtensionNames = wanted.data();
  const XrResult created = xrCreateInstance(&info, &instance_);
  if (created == XR_ERROR_RUNTIME_UNAVAILABLE || created == XR_ERROR_RUNTIME_FAILURE) {
    instance_ = XR_NULL_HANDLE;
    throw OpenXrUnavailable("no OpenXR runtime (" + result_name(created) + "): " + runtime_help());
  }
  check(created, "xrCreateInstance");

  XrInstanceProperties props{XR_TYPE_INSTANCE_PROPERTIES};
  check(xrGetInstanceProperties(instance_, &props), "xrGetInstanceProperties");
  runtime_ = std::string(props.runtimeName) + " " +
             std::to_string(XR_VERSION_MAJOR(props.runtimeVersion)) + "." +
             std::to_string(XR_VERSION_MINOR(props.runtimeVersion)) + "." +
             std::to_string(XR_VERSION_PATCH(props.runtimeVersion));

  XrSystemGetInfo system{XR_TYPE_SYSTEM_GET_INFO};
  system.formFactor = XR_FORM_FACTOR_HEAD_MOUNTED_DISPLAY;
  const XrResult found = xrGetSystem(instance_, &system, &system_);
  if (found == XR_ERROR_FORM_FACTOR_UNAVAILABLE)
    throw NoHeadset("the OpenXR runtime (" + runtime_ +
                    ") sees no headset: connect it, put it on or wake it up");
  check(found, "xrGetSystem");
}

void OpenXrSession::create_session(const GlxContext& gl) {
  auto requirements = get_proc<PFN_xrGetOpenGLGraphicsRequirementsKHR>(
      instance_, "xrGetOpenGLGraphicsRequirementsKHR");
  XrGraphicsRequirementsOpenGLKHR needs{XR_TYPE_GRAPHICS_REQUIREMENTS_OPENGL_KHR};
  check(requirements(instance_, system_, &needs), "xrGetOpenGLGraphicsRequirementsKHR");
  const XrVersion ours = XR_MAKE_VERSION(epoxy_gl_version() / 10, epoxy_gl_version() % 10, 0);
  if (ours < needs.minApiVersionSupported)
    throw OpenXrUnavailable("the OpenXR runtime needs OpenGL " +
                            std::to_string(XR_VERSION_MAJOR(needs.minApiVersionSupported)) + "." +
                            std::to_string(XR_VERSION_MINOR(needs.minApiVersionSupported)) +
                            ", the context has " + std::to_string(epoxy_gl_version() / 10) + "." +
                            std::to_string(epoxy_gl_version() % 10));

  XrGraphicsBindingOpenGLXlibKHR binding{XR_TYPE_GRAPHICS_BINDING_OPENGL_XLIB_KHR};
  binding.xDisplay = static_cast<Display*>(gl.display);
  binding.visualid = std::uint32_t(gl.visual_id);
  binding.glxFBConfig = static_cast<GLXFBConfig>(gl.fb_config);
  binding.glxDrawable = GLXDrawable(gl.drawable);
  binding.glxContext = static_cast<GLXContext>(gl.context);
  XrSessionCreateInfo info{XR_TYPE_SESSION_CREATE_INFO};
  info.next = &binding;
  info.systemId = system_;
  check(xrCreateSession(instance_, &info, &session_), "xrCreateSession");

  std::uint32_t count = 0;
  check(xrEnumerateReferenceSpaces(session_, 0, &count, nullptr), "xrEnumerateReferenceSpaces");
  std::vector<XrReferenceSpaceType> spaces(count);
  check(xrEnumerateReferenceSpaces(session_, count, &count, spaces.data()),
        "xrEnumerateReferenceSpaces");
  stage_ = std::find(spaces.begin(), spaces.end(), XR_REFERENCE_SPACE_TYPE_STAGE) != spaces.end();
  XrReferenceSpaceCreateInfo space{XR_TYPE_REFERENCE_SPACE_CREATE_INFO};
  space.poseInReferenceSpace = identity_pose();
  space.referenceSpaceType = stage_ ? XR_REFERENCE_SPACE_TYPE_STAGE : XR_REFERENCE_SPACE_TYPE_LOCAL;
  check(xrCreateReferenceSpace(session_, &space, &base_), "xrCreateReferenceSpace");
  space.referenceSpaceType = XR_REFERENCE_SPACE_TYPE_VIEW;
  check(xrCreateReferenceSpace(session_, &space, &view_space_), "xrCreateReferenceSpace");

  check(xrEnumerateEnvironmentBlendModes(
            instance_, system_, XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO, 0, &count, nullptr),
        "xrEnumerateEnvironmentBlendModes");
  std::vector<XrEnvironmentBlendMode> blends(count);
  check(xrEnumerateEnvironmentBlendModes(instance_, system_,
                                         XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO, count, &count,
                                         blends.data()),
        "xrEnumerateEnvironmentBlendModes");
  if (!blends.empty()) blend_ = blends.front();
}

void OpenXrSession::create_swapchains() {
  std::uint32_t count = 0;
  check(xrEnumerateViewConfigurationViews(
            instance_, system_, XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO, 0, &count, nullptr),
        "xrEnumerateViewConfigurationViews");
  std::vector<XrViewConfigurationView> views(count, {XR_TYPE_VIEW_CONFIGURATION_VIEW});
  check(xrEnumerateViewConfigurationViews(instance_, system_,
                                          XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO, count, &count,
                                          views.data()),
        "xrEnumerateViewConfigurationViews");
  if (views.size() != 2)
    throw OpenXrError("the runtime's stereo view configuration has " +
                      std::to_string(views.size()) + " views, not 2");
  width_ = int(views[0].recommendedImageRectWidth);
  height_ = int(views[0].recommendedImageRectHeight);

  check(xrEnumerateSwapchainFormats(session_, 0, &count, nullptr), "xrEnumerateSwapchainFormats");
  std::vector<std::int64_t> formats(count);
  check(xrEnumerateSwapchainFormats(session_, count, &count, formats.data()),
        "xrEnumerateSwapchainFormats");
  const auto first_of = [&](std::initializer_list<std::int64_t> wanted) -> std::int64_t {
    for (std::int64_t w : wanted)
      if (std::find(formats.begin(), formats.end(), w) != formats.end()) return w;
    return 0;
  };
  // sRGB storage without GL_FRAMEBUFFER_SRGB: the renderer's colours are stored as they are and
  // read as sRGB, so the headset shows what the desktop window shows.
  const std::int64_t colour = first_of({GL_SRGB8_ALPHA8, GL_RGBA8});
  if (!colour) throw OpenXrError("the runtime offers no RGBA8 or SRGB8_ALPHA8 swapchain");
  colour_format_ = colour;
  const std::int64_t depth = depth_ ? first_of({GL_DEPTH_COMPONENT24, GL_DEPTH_COMPONENT32F,
                                                GL_DEPTH_COMPONENT16})
                                    : 0;
  depth_ = depth != 0;

  for (int eye = 0; eye < 2; ++eye) {
    colour_[eye] = make_chain(
        colour, XR_SWAPCHAIN_USAGE_COLOR_ATTACHMENT_BIT | XR_SWAPCHAIN_USAGE_SAMPLED_BIT, width_,
        height_);
    if (depth_)
      depth_chain_[eye] = make_chain(depth, XR_SWAPCHAIN_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, width_,
                                     height_);
  }
}

OpenXrSession::Chain OpenXrSession::make_chain(std::int64_t format, XrSwapchainUsageFlags usage,
                                               int width, int height) {
  XrSwapchainCreateInfo info{XR_TYPE_SWAPCHAIN_CREATE_INFO};
  info.usageFlags = usage;
  info.format = format;
  info.sampleCount = 1;
  info.width = std::uint32_t(width);
  info.height = std::uint32_t(height);
  info.faceCount = 1;
  info.arraySize = 1;
  info.mipCount = 1;
  Chain chain;
  check(xrCreateSwapchain(session_, &info, &chain.handle), "xrCreateSwapchain");
  std::uint32_t n = 0;
  check(xrEnumerateSwapchainImages(chain.handle, 0, &n, nullptr), "xrEnumerateSwapchainImages");
  std::vector<XrSwapchainImageOpenGLKHR> images(n, {XR_TYPE_SWAPCHAIN_IMAGE_OPENGL_KHR});
  check(xrEnumerateSwapchainImages(chain.handle, n, &n,
                                   reinterpret_cast<XrSwapchainImageBaseHeader*>(images.data())),
        "xrEnumerateSwapchainImages");
  for (const auto& image : images) chain.images.push_back(image.image);
  return chain;
}

void OpenXrSession::create_actions() {
  const auto path = [&](const std::string& s) {
    XrPath p = XR_NULL_PATH;
    check(xrStringToPath(instance_, s.c_str(), &p), "xrStringToPath");
    return p;
  };
  hand_paths_ = {path("/user/hand/left"), path("/user/hand/right")};
  XrActionSetCreateInfo set{XR_TYPE_ACTION_SET_CREATE_INFO};
  std::strcpy(set.actionSetName, "tsg");
  std::strcpy(set.localizedActionSetName, "Tensegrity");
  check(xrCreateActionSet(instance_, &set, &action_set_), "xrCreateActionSet");
  for (VrControl c : vr_controls) {
    const VrControlInfo& i = info(c);
    XrActionCreateInfo a{XR_TYPE_ACTION_CREATE_INFO};
    std::strcpy(a.actionName, i.name);
    std::strcpy(a.localizedActionName, i.localized);
    a.actionType = i.kind == VrControlKind::pose      ? XR_ACTION_TYPE_POSE_INPUT
                   : i.kind == VrControlKind::boolean ? XR_ACTION_TYPE_BOOLEAN_INPUT
                   : i.kind == VrControlKind::scalar  ? XR_ACTION_TYPE_FLOAT_INPUT
                                                      : XR_ACTION_TYPE_VIBRATION_OUTPUT;
    a.countSubactionPaths = 2;
    a.subactionPaths = hand_paths_.data();
    check(xrCreateAction(action_set_, &a, &actions_[std::size_t(c)]), "xrCreateAction");
  }
  // Each profile on its own: a runtime that does not know one refuses only that one.
  for (const VrProfileBindings& p : suggested_bindings()) {
    std::vector<XrActionSuggestedBinding> bindings;
    for (const VrBinding& b : p.bindings)
      bindings.push_back({actions_[std::size_t(b.control)], path(b.path)});
    XrInteractionProfileSuggestedBinding s{XR_TYPE_INTERACTION_PROFILE_SUGGESTED_BINDING};
    s.interactionProfile = path(p.profile);
    s.countSuggestedBindings = std::uint32_t(bindings.size());
    s.suggestedBindings = bindings.data();
    if (XR_SUCCEEDED(xrSuggestInteractionProfileBindings(instance_, &s)))
      profiles_.push_back(p.profile);
  }
  XrSessionActionSetsAttachInfo attach{XR_TYPE_SESSION_ACTION_SETS_ATTACH_INFO};
  attach.countActionSets = 1;
  attach.actionSets = &action_set_;
  check(xrAttachSessionActionSets(session_, &attach), "xrAttachSessionActionSets");
  for (int h = 0; h < 2; ++h) {
    XrActionSpaceCreateInfo s{XR_TYPE_ACTION_SPACE_CREATE_INFO};
    s.subactionPath = hand_paths_[h];
    s.poseInActionSpace = identity_pose();
    s.action = actions_[std::size_t(VrControl::aim)];
    check(xrCreateActionSpace(session_, &s, &aim_spaces_[h]), "xrCreateActionSpace");
    s.action = actions_[std::size_t(VrControl::grip)];
    check(xrCreateActionSpace(session_, &s, &grip_spaces_[h]), "xrCreateActionSpace");
  }

  // Hand tracking, when the extension is on and the system tracks hands.
  if (std::find(extensions_.begin(), extensions_.end(), XR_EXT_HAND_TRACKING_EXTENSION_NAME) ==
      extensions_.end())
    return;
  XrSystemHandTrackingPropertiesEXT hands{XR_TYPE_SYSTEM_HAND_TRACKING_PROPERTIES_EXT};
  XrSystemProperties props{XR_TYPE_SYSTEM_PROPERTIES};
  props.next = &hands;
  check(xrGetSystemProperties(instance_, system_, &props), "xrGetSystemProperties");
  if (!hands.supportsHandTracking) return;
  auto create = get_proc<PFN_xrCreateHandTrackerEXT>(instance_, "xrCreateHandTrackerEXT");
  locate_hand_joints_ = get_proc<PFN_xrLocateHandJointsEXT>(instance_, "xrLocateHandJointsEXT");
  destroy_hand_tracker_ = get_proc<PFN_xrDestroyHandTrackerEXT>(instance_,
                                                                "xrDestroyHandTrackerEXT");
  for (int h = 0; h < 2; ++h) {
    XrHandTrackerCreateInfoEXT t{XR_TYPE_HAND_TRACKER_CREATE_INFO_EXT};
    t.hand = h == 0 ? XR_HAND_LEFT_EXT : XR_HAND_RIGHT_EXT;
    t.handJointSet = XR_HAND_JOINT_SET_DEFAULT_EXT;
    check(create(session_, &t, &hand_trackers_[h]), "xrCreateHandTrackerEXT");
  }
}

std::string OpenXrSession::current_profile(Hand hand) const {
  XrInteractionProfileState state{XR_TYPE_INTERACTION_PROFILE_STATE};
  if (XR_FAILED(xrGetCurrentInteractionProfile(session_, hand_paths_[std::size_t(hand)], &state)) ||
      state.interactionProfile == XR_NULL_PATH)
    return "";
  char buf[XR_MAX_PATH_LENGTH] = {};
  std::uint32_t n = 0;
  if (XR_FAILED(xrPathToString(instance_, state.interactionProfile, sizeof buf, &n, buf)))
    return "";
  return buf;
}

bool OpenXrSession::poll(std::vector<std::string>& events) {
  for (;;) {
    XrEventDataBuffer event{XR_TYPE_EVENT_DATA_BUFFER};
    const XrResult r = xrPollEvent(instance_, &event);
    if (r == XR_EVENT_UNAVAILABLE) return true;
    check(r, "xrPollEvent");
    switch (event.type) {
      case XR_TYPE_EVENT_DATA_INSTANCE_LOSS_PENDING:
        throw SessionLost("the OpenXR instance is about to be lost");
      case XR_TYPE_EVENT_DATA_EVENTS_LOST:
        events.push_back("OpenXR events were lost (the queue overflowed)");
        break;
      case XR_TYPE_EVENT_DATA_INTERACTION_PROFILE_CHANGED:
        events.push_back("controllers: left " + current_profile(Hand::left) + ", right " +
                         current_profile(Hand::right));
        break;
      case XR_TYPE_EVENT_DATA_SESSION_STATE_CHANGED: {
        const auto& s = reinterpret_cast<const XrEventDataSessionStateChanged&>(event);
        state_ = s.state;
        events.push_back(std::string("session ") + state_name(state_));
        if (state_ == XR_SESSION_STATE_READY) {
          XrSessionBeginInfo begin{XR_TYPE_SESSION_BEGIN_INFO};
          begin.primaryViewConfigurationType = XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO;
          check(xrBeginSession(session_, &begin), "xrBeginSession");
          running_ = true;
        } else if (state_ == XR_SESSION_STATE_STOPPING) {
          running_ = false;
          check(xrEndSession(session_), "xrEndSession");
        } else if (state_ == XR_SESSION_STATE_EXITING) {
          return false;
        } else if (state_ == XR_SESSION_STATE_LOSS_PENDING) {
          throw SessionLost("the OpenXR session is about to be lost (LOSS_PENDING)");
        }
        break;
      }
      default: break;
    }
  }
}

OpenXrSession::Frame OpenXrSession::begin_frame() {
  XrFrameWaitInfo wait{XR_TYPE_FRAME_WAIT_INFO};
  XrFrameState state{XR_TYPE_FRAME_STATE};
  check(xrWaitFrame(session_, &wait, &state), "xrWaitFrame");
  XrFrameBeginInfo begin{XR_TYPE_FRAME_BEGIN_INFO};
  check(xrBeginFrame(session_, &begin), "xrBeginFrame");
  return {state.predictedDisplayTime, double(state.predictedDisplayPeriod) * 1e-9,
          state.shouldRender == XR_TRUE};
}

std::optional<std::array<EyeView, 2>> OpenXrSession::views(XrTime time) {
  XrViewLocateInfo info{XR_TYPE_VIEW_LOCATE_INFO};
  info.viewConfigurationType = XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO;
  info.displayTime = time;
  info.space = base_;
  XrViewState state{XR_TYPE_VIEW_STATE};
  XrView views[2] = {{XR_TYPE_VIEW}, {XR_TYPE_VIEW}};
  std::uint32_t n = 0;
  check(xrLocateViews(session_, &info, &state, 2, &n, views), "xrLocateViews");
  constexpr XrViewStateFlags both = XR_VIEW_STATE_POSITION_VALID_BIT |
                                    XR_VIEW_STATE_ORIENTATION_VALID_BIT;
  if (n != 2 || (state.viewStateFlags & both) != both) return std::nullopt;
  std::array<EyeView, 2> out;
  for (int eye = 0; eye < 2; ++eye)
    out[eye] = {to_pose(views[eye].pose),
                {views[eye].fov.angleLeft, views[eye].fov.angleRight, views[eye].fov.angleUp,
                 views[eye].fov.angleDown}};
  return out;
}

unsigned OpenXrSession::next_image(Chain& chain) {
  if (chain.handle == XR_NULL_HANDLE) return 0;
  XrSwapchainImageAcquireInfo acquire{XR_TYPE_SWAPCHAIN_IMAGE_ACQUIRE_INFO};
  check(xrAcquireSwapchainImage(chain.handle, &acquire, &chain.acquired),
        "xrAcquireSwapchainImage");
  XrSwapchainImageWaitInfo wait{XR_TYPE_SWAPCHAIN_IMAGE_WAIT_INFO};
  wait.timeout = XR_INFINITE_DURATION;
  check(xrWaitSwapchainImage(chain.handle, &wait), "xrWaitSwapchainImage");
  return chain.images.at(chain.acquired);
}

void OpenXrSession::release_image(Chain& chain) {
  if (chain.handle == XR_NULL_HANDLE) return;
  XrSwapchainImageReleaseInfo release{XR_TYPE_SWAPCHAIN_IMAGE_RELEASE_INFO};
  check(xrReleaseSwapchainImage(chain.handle, &release), "xrReleaseSwapchainImage");
}

std::pair<unsigned, unsigned> OpenXrSession::acquire(int eye) {
  const unsigned colour = next_image(colour_[eye]);
  return {colour, next_image(depth_chain_[eye])};
}

void OpenXrSession::release(int eye) {
  release_image(colour_[eye]);
  release_image(depth_chain_[eye]);
}

unsigned OpenXrSession::acquire_quad(int width, int height) {
  if (quad_.handle == XR_NULL_HANDLE) {
    quad_ = make_chain(colour_format_,
                       XR_SWAPCHAIN_USAGE_COLOR_ATTACHMENT_BIT | XR_SWAPCHAIN_USAGE_SAMPLED_BIT,
                       width, height);
    quad_width_ = width, quad_height_ = height;
  }
  return next_image(quad_);
}

void OpenXrSession::release_quad() {
  release_image(quad_);
  quad_ready_ = true;
}

void OpenXrSession::end_frame(const Frame& frame,
                              const std::optional<std::array<EyeView, 2>>& drawn, double near_m,
                              double far_m, const std::optional<QuadLayer>& quad) {
  XrCompositionLayerProjectionView views[2] = {{XR_TYPE_COMPOSITION_LAYER_PROJECTION_VIEW},
                                               {XR_TYPE_COMPOSITION_LAYER_PROJECTION_VIEW}};
  XrCompositionLayerDepthInfoKHR depths[2] = {{XR_TYPE_COMPOSITION_LAYER_DEPTH_INFO_KHR},
                                              {XR_TYPE_COMPOSITION_LAYER_DEPTH_INFO_KHR}};
  XrCompositionLayerProjection layer{XR_TYPE_COMPOSITION_LAYER_PROJECTION};
  XrCompositionLayerQuad panel{XR_TYPE_COMPOSITION_LAYER_QUAD};
  const XrCompositionLayerBaseHeader* layers[2] = {
      reinterpret_cast<const XrCompositionLayerBaseHeader*>(&layer),
      reinterpret_cast<const XrCompositionLayerBaseHeader*>(&panel)};
  XrFrameEndInfo end{XR_TYPE_FRAME_END_INFO};
  end.displayTime = frame.display_time;
  end.environmentBlendMode = blend_;
  if (drawn) {
    for (int eye = 0; eye < 2; ++eye) {
      const EyeView& v = (*drawn)[eye];
      views[eye].pose = to_xr(v.pose);
      views[eye].fov = {float(v.fov.left), float(v.fov.right), float(v.fov.up), float(v.fov.down)};
      views[eye].subImage.swapchain = colour_[eye].handle;
      views[eye].subImage.imageRect = {{0, 0}, {width_, height_}};
      if (depth_) {
        depths[eye].subImage.swapchain = depth_chain_[eye].handle;
        depths[eye].subImage.imageRect = {{0, 0}, {width_, height_}};
        depths[eye].minDepth = 0;
        depths[eye].maxDepth = 1;
        depths[eye].nearZ = float(near_m);
        depths[eye].farZ = float(far_m);
        views[eye].next = &depths[eye];
      }
    }
    layer.space = base_;
    layer.viewCount = 2;
    layer.views = views;
    end.layerCount = 1;
    end.layers = layers;
    if (quad && quad_ready_) {
      panel.layerFlags = XR_COMPOSITION_LAYER_BLEND_TEXTURE_SOURCE_ALPHA_BIT;
      panel.space = base_;
      panel.eyeVisibility = XR_EYE_VISIBILITY_BOTH;
      panel.subImage.swapchain = quad_.handle;
      panel.subImage.imageRect = {{0, 0}, {quad_width_, quad_height_}};
      panel.pose = to_xr(quad->pose);
      panel.size = {float(quad->width_m), float(quad->height_m)};
      end.layerCount = 2;
    }
  }
  check(xrEndFrame(session_, &end), "xrEndFrame");
}

void OpenXrSession::sync_actions() {
  XrActiveActionSet active{action_set_, XR_NULL_PATH};
  XrActionsSyncInfo sync{XR_TYPE_ACTIONS_SYNC_INFO};
  sync.countActiveActionSets = 1;
  sync.activeActionSets = &active;
  const XrResult r = xrSyncActions(session_, &sync);
  if (r == XR_SESSION_NOT_FOCUSED) return;  // inputs stay idle while another app has focus
  check(r, "xrSyncActions");
}

std::optional<Pose> OpenXrSession::locate(XrSpace space, XrTime time) {
  XrSpaceLocation location{XR_TYPE_SPACE_LOCATION};
  check(xrLocateSpace(space, base_, time, &location), "xrLocateSpace");
  constexpr XrSpaceLocationFlags both = XR_SPACE_LOCATION_POSITION_VALID_BIT |
                                        XR_SPACE_LOCATION_ORIENTATION_VALID_BIT;
  if ((location.locationFlags & both) != both) return std::nullopt;
  return to_pose(location.pose);
}

ControllerInput OpenXrSession::controller(Hand hand, XrTime time) {
  const std::size_t h = std::size_t(hand);
  ControllerInput in;
  XrActionStateGetInfo get{XR_TYPE_ACTION_STATE_GET_INFO};
  get.subactionPath = hand_paths_[h];
  const auto pose_active = [&](VrControl c) {
    get.action = actions_[std::size_t(c)];
    XrActionStatePose state{XR_TYPE_ACTION_STATE_POSE};
    check(xrGetActionStatePose(session_, &get, &state), "xrGetActionStatePose");
    return state.isActive == XR_TRUE;
  };
  const auto scalar = [&](VrControl c) {
    get.action = actions_[std::size_t(c)];
    XrActionStateFloat state{XR_TYPE_ACTION_STATE_FLOAT};
    check(xrGetActionStateFloat(session_, &get, &state), "xrGetActionStateFloat");
    return state.isActive ? state.currentState : 0.0f;
  };
  if (pose_active(VrControl::aim)) in.aim = locate(aim_spaces_[h], time);
  if (pose_active(VrControl::grip)) in.grip = locate(grip_spaces_[h], time);
  in.grab = scalar(VrControl::grab);
  in.squeeze = scalar(VrControl::squeeze);
  get.action = actions_[std::size_t(VrControl::menu)];
  XrActionStateBoolean menu{XR_TYPE_ACTION_STATE_BOOLEAN};
  check(xrGetActionStateBoolean(session_, &get, &menu), "xrGetActionStateBoolean");
  in.menu_pressed = menu.isActive && menu.changedSinceLastSync && menu.currentState;
  return in;
}

std::optional<HandJoints> OpenXrSession::hand_joints(Hand hand, XrTime time) {
  const XrHandTrackerEXT tracker = hand_trackers_[std::size_t(hand)];
  if (tracker == XR_NULL_HANDLE) return std::nullopt;
  HandJoints out;
  XrHandJointsLocateInfoEXT info{XR_TYPE_HAND_JOINTS_LOCATE_INFO_EXT};
  info.baseSpace = base_;
  info.time = time;
  XrHandJointLocationsEXT locations{XR_TYPE_HAND_JOINT_LOCATIONS_EXT};
  locations.jointCount = XR_HAND_JOINT_COUNT_EXT;
  locations.jointLocations = out.joints;
  check(locate_hand_joints_(tracker, &info, &locations), "xrLocateHandJointsEXT");
  out.active = locations.isActive == XR_TRUE;
  return out;
}

std::optional<Pose> OpenXrSession::head(XrTime time) { return locate(view_space_, time); }

void OpenXrSession::vibrate(Hand hand, const Vibration& v, XrDuration duration_ns) {
  XrHapticActionInfo info{XR_TYPE_HAPTIC_ACTION_INFO};
  info.action = actions_[std::size_t(VrControl::vibrate)];
  info.subactionPath = hand_paths_[std::size_t(hand)];
  bool& on = vibrating_[std::size_t(hand)];
  if (v.amplitude <= 0) {
    if (on) check(xrStopHapticFeedback(session_, &info), "xrStopHapticFeedback");
    on = false;
    return;
  }
  on = true;
  XrHapticVibration vibration{XR_TYPE_HAPTIC_VIBRATION};
  vibration.amplitude = v.amplitude;
  vibration.frequency = v.frequency_hz > 0 ? v.frequency_hz : XR_FREQUENCY_UNSPECIFIED;
  vibration.duration = duration_ns;
  check(xrApplyHapticFeedback(session_, &info,
                              reinterpret_cast<const XrHapticBaseHeader*>(&vibration)),
        "xrApplyHapticFeedback");
}

}  // namespace tsg
