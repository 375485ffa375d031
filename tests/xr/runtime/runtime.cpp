// tsg test runtime: a small OpenXR runtime for the project's end-to-end VR tests.
//
// The real OpenXR loader (Debian's 1.0.20) loads this module through XR_RUNTIME_JSON (the
// manifest tsg_test_runtime.json that CMake writes beside it) and negotiates with
// xrNegotiateLoaderRuntimeInterface, the one symbol the module exports; every other entry point
// comes from xrGetInstanceProcAddr. There is no headset: a script (TSG_XR_TEST_SCRIPT, script.h)
// says what the head, the controllers and the hands do, frame by frame, and which failures to
// play (runtime unavailable, no headset, session loss, exit, the session hidden); the runtime
// checks what the app asks, and logs what it did and submitted to TSG_XR_TEST_LOG, one line per
// event (README.md), for a test to read.
//
// One stereo HMD system with XR_KHR_opengl_enable (Xlib), XR_EXT_hand_tracking (hands replayed
// from a recording) and XR_KHR_composition_layer_depth; OpenGL swapchains are made in the app's
// current context, and the submitted images are read back for the log and for the captures.
// Time is synthetic: frame k of a session is displayed at t0 + k·period, so a test runs as fast
// as the machine goes unless the script says `pace on`. All calls are serialised by one mutex.
// The module is linked -z nodelete: the loader unloads a runtime when its last instance goes, and
// the scripted counts (`unavailable N`, `no_hmd N`, the frame events) must last the process.

#define XR_USE_PLATFORM_XLIB
#define XR_USE_GRAPHICS_API_OPENGL
#include <epoxy/gl.h>
#include <epoxy/glx.h>
#include <openxr/openxr.h>
#include <openxr/openxr_platform.h>
#include <openxr/openxr_reflection.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "gl_images.h"
#include "pose.h"
#include "script.h"

// The loader–runtime interface of the OpenXR loader (its loader_interfaces.h, which Debian does
// not ship): what the loader hands to xrNegotiateLoaderRuntimeInterface and what it gets back.
enum XrLoaderInterfaceStructs : int {
  XR_LOADER_INTERFACE_STRUCT_UNINTIALIZED = 0,
  XR_LOADER_INTERFACE_STRUCT_LOADER_INFO = 1,
  XR_LOADER_INTERFACE_STRUCT_API_LAYER_REQUEST = 2,
  XR_LOADER_INTERFACE_STRUCT_RUNTIME_REQUEST = 3,
};
constexpr uint32_t XR_LOADER_INFO_STRUCT_VERSION = 1;
constexpr uint32_t XR_RUNTIME_INFO_STRUCT_VERSION = 1;
constexpr uint32_t XR_CURRENT_LOADER_RUNTIME_VERSION = 1;

struct XrNegotiateLoaderInfo {
  XrLoaderInterfaceStructs structType;  // XR_LOADER_INTERFACE_STRUCT_LOADER_INFO
  uint32_t structVersion;               // XR_LOADER_INFO_STRUCT_VERSION
  size_t structSize;                    // sizeof(XrNegotiateLoaderInfo)
  uint32_t minInterfaceVersion;
  uint32_t maxInterfaceVersion;
  XrVersion minApiVersion;
  XrVersion maxApiVersion;
};

struct XrNegotiateRuntimeRequest {
  XrLoaderInterfaceStructs structType;  // XR_LOADER_INTERFACE_STRUCT_RUNTIME_REQUEST
  uint32_t structVersion;               // XR_RUNTIME_INFO_STRUCT_VERSION
  size_t structSize;                    // sizeof(XrNegotiateRuntimeRequest)
  uint32_t runtimeInterfaceVersion;     // set by the runtime
  XrVersion runtimeApiVersion;          // set by the runtime
  PFN_xrGetInstanceProcAddr getInstanceProcAddr;
};

static_assert(sizeof(XrNegotiateLoaderInfo) == 40 &&
              offsetof(XrNegotiateLoaderInfo, minApiVersion) == 24);
static_assert(sizeof(XrNegotiateRuntimeRequest) == 40 &&
              offsetof(XrNegotiateRuntimeRequest, getInstanceProcAddr) == 32);

namespace tsg::xr_runtime {
namespace {

// ---------------------------------------------------------------------------------------------
// Objects. A handle is the object's id; ids are unique over all kinds, so that a handle of the
// wrong kind is not found (XR_ERROR_HANDLE_INVALID).

using Id = uint64_t;
static_assert(sizeof(XrInstance) == sizeof(Id), "handles are pointers on this platform");

template <class Handle>
Handle handle_of(Id id) {
  return reinterpret_cast<Handle>(static_cast<uintptr_t>(id));
}
template <class Handle>
Id id_of(Handle handle) {
  return static_cast<Id>(reinterpret_cast<uintptr_t>(handle));
}

constexpr XrSystemId system_id = 1;

struct Event {
  XrStructureType type;  // SESSION_STATE_CHANGED or INTERACTION_PROFILE_CHANGED
  Id session;
  XrSessionState state;
  XrTime time;
};

struct Binding {
  Id action;
  std::string path;
};

struct Instance {
  Id id = 0;
  std::vector<std::string> extensions;
  bool graphics_requirements_queried = false;
  bool action_sets_attached = false;                     // by any session: bindings are then fixed
  std::vector<std::string> paths;                        // XrPath p is paths[p - 1]
  std::map<std::string, std::vector<Binding>> bindings;  // suggested, by interaction profile
  std::deque<Event> events;

  bool enabled(const char* extension) const {
    return std::find(extensions.begin(), extensions.end(), extension) != extensions.end();
  }
};

// An action's state in one subaction slot (XR_NULL_PATH: all), as of the last xrSyncActions.
struct ActionState {
  bool active = false;
  float value = 0.0f;
  bool changed = false;
  XrTime last_change = 0;
  std::string pose_source;  // pose actions: the input that places their spaces
};

struct Session {
  Id id = 0, instance = 0;
  XrSessionState state = XR_SESSION_STATE_UNKNOWN;
  bool running = false, lost = false;
  bool hidden = false;  // by `hide`, until frame hidden_until
  int64_t hidden_until = 0;
  int64_t frame = 0;  // successful xrEndFrame calls since xrBeginSession
  int64_t waits = 0;  // xrWaitFrame calls since xrBeginSession
  XrTime first_display_time = 0, last_display_time = 0;
  std::chrono::steady_clock::time_point pace_start;
  std::optional<XrTime> waited;  // the display time of the waited frame not begun yet
  std::optional<XrTime> begun;   // the display time of the frame between begin and end
  std::vector<Id> action_sets;   // attached
  std::map<std::pair<Id, XrPath>, ActionState> action_states;
  std::array<int64_t, 2> hand_checked_frame{-1, -1};  // per Hand: the frame last looked at
  std::array<int, 2> hand_logged{-1, -1};             // per Hand: -1 not yet, 0 lost, 1 tracked
};

struct Space {
  Id id = 0, session = 0;
  XrReferenceSpaceType reference = XR_REFERENCE_SPACE_TYPE_LOCAL;
  Id action = 0;  // an action space when not 0
  XrPath subaction = XR_NULL_PATH;
  XrPosef offset = identity_pose;
};

struct Swapchain {
  Id id = 0, session = 0;
  int64_t format = 0;
  uint32_t width = 0, height = 0;
  std::vector<uint32_t> images;  // OpenGL texture names
  uint32_t next = 0;
  std::optional<uint32_t> acquired;
  bool waited = false;
  std::optional<uint32_t> released;  // the image last released
};

struct ActionSet {
  Id id = 0, instance = 0;
  std::string name, localized;
  bool attached = false;
};

struct Action {
  Id id = 0, set = 0;
  std::string name, localized;
  XrActionType type = XR_ACTION_TYPE_BOOLEAN_INPUT;
  std::vector<XrPath> subactions;
};

struct HandTracker {
  Id id = 0, session = 0;
  Hand hand = left_hand;
};

struct Runtime {
  bool script_read = false;
  Script script;
  Id next_id = 1;
  int64_t create_instance_calls = 0, get_system_calls = 0, instances_created = 0;
  std::map<Id, Instance> instances;
  std::map<Id, Session> sessions;
  std::map<Id, Space> spaces;
  std::map<Id, Swapchain> swapchains;
  std::map<Id, ActionSet> action_sets;
  std::map<Id, Action> actions;
  std::map<Id, HandTracker> hand_trackers;
};

std::mutex runtime_mutex;
Runtime rt;

template <class T>
T& add(std::map<Id, T>& objects, T object) {
  object.id = rt.next_id++;
  return objects.emplace(object.id, std::move(object)).first->second;
}

template <class T, class Handle>
T* find(std::map<Id, T>& objects, Handle handle) {
  auto it = objects.find(id_of(handle));
  return it == objects.end() ? nullptr : &it->second;
}

template <class T>
void remove(std::map<Id, T>& objects, Id id) {  // the id by value: it may live in the object
  objects.erase(id);
}

// The script, read at the first call that needs it; its errors are printed once.
Script& script() {
  if (!rt.script_read) {
    const char* file = std::getenv("TSG_XR_TEST_SCRIPT");
    rt.script = read_script(file ? file : "");
    rt.script_read = true;
    for (const std::string& e : rt.script.errors)
      std::fprintf(stderr, "tsg test runtime: %s\n", e.c_str());
  }
  return rt.script;
}

XrTime now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

int64_t period_ns() { return std::llround(1e9 / script().display_rate); }

// Frame k of a session is displayed k periods after its first, rounded to the nanosecond once
// (not k times), so that frame 198 at 90 Hz is 2.2 s in, as a test would count.
int64_t frame_offset_ns(int64_t k) {
  return std::llround(static_cast<double>(k) * 1e9 / script().display_rate);
}

XrPosef head_pose() { return {{0.0f, 0.0f, 0.0f, 1.0f}, script().head}; }

// ---------------------------------------------------------------------------------------------
// The log and names.

[[gnu::format(printf, 1, 2)]] void log_line(const char* format, ...) {
  const char* file = std::getenv("TSG_XR_TEST_LOG");
  if (!file || !*file) return;
  std::FILE* f = std::fopen(file, "a");
  if (!f) return;
  va_list args;
  va_start(args, format);
  std::vfprintf(f, format, args);
  va_end(args);
  std::fputc('\n', f);
  std::fclose(f);
}

const char* result_name(XrResult result) {
  // clang-format off
#define TSG_NAME(name, value) case name: return #name;
  switch (result) {
    XR_LIST_ENUM_XrResult(TSG_NAME)
    default: return nullptr;
  }
#undef TSG_NAME
  // clang-format on
}

// The name of a result, or XR_UNKNOWN_SUCCESS_n / XR_UNKNOWN_FAILURE_n as OpenXR spells them.
std::string result_string(XrResult result) {
  if (const char* name = result_name(result)) return name;
  return std::string(XR_SUCCEEDED(result) ? "XR_UNKNOWN_SUCCESS_" : "XR_UNKNOWN_FAILURE_") +
         std::to_string(static_cast<int>(result));
}

const char* structure_type_name(XrStructureType type) {
  // clang-format off
#define TSG_NAME(name, value) case name: return #name;
  switch (type) {
    XR_LIST_ENUM_XrStructureType(TSG_NAME)
    default: return nullptr;
  }
#undef TSG_NAME
  // clang-format on
}

const char* state_name(XrSessionState state) {
  switch (state) {
    case XR_SESSION_STATE_IDLE: return "idle";
    case XR_SESSION_STATE_READY: return "ready";
    case XR_SESSION_STATE_SYNCHRONIZED: return "synchronized";
    case XR_SESSION_STATE_VISIBLE: return "visible";
    case XR_SESSION_STATE_FOCUSED: return "focused";
    case XR_SESSION_STATE_STOPPING: return "stopping";
    case XR_SESSION_STATE_LOSS_PENDING: return "loss_pending";
    case XR_SESSION_STATE_EXITING: return "exiting";
    default: return "unknown";
  }
}

// ---------------------------------------------------------------------------------------------
// Helpers for OpenXR's calling conventions.

template <std::size_t N>
void copy_string(char (&to)[N], const std::string& from) {
  std::snprintf(to, N, "%s", from.c_str());
}

// The two-call idiom: the count always, the items when there is room for all of them.
template <class T, class Write>
XrResult two_call(uint32_t capacity, uint32_t* count, T* out, std::size_t n, Write write) {
  if (!count) return XR_ERROR_VALIDATION_FAILURE;
  *count = static_cast<uint32_t>(n);
  if (capacity == 0) return XR_SUCCESS;
  if (capacity < n) return XR_ERROR_SIZE_INSUFFICIENT;
  if (!out) return XR_ERROR_VALIDATION_FAILURE;
  for (std::size_t i = 0; i < n; ++i) write(out[i], i);
  return XR_SUCCESS;
}

// The same for structures, each of which must carry its type.
template <class T, class Write>
XrResult two_call_typed(uint32_t capacity, uint32_t* count, T* out, std::size_t n,
                        XrStructureType type, Write write) {
  if (out && capacity >= n)
    for (std::size_t i = 0; i < n; ++i)
      if (out[i].type != type) return XR_ERROR_VALIDATION_FAILURE;
  return two_call(capacity, count, out, n, write);
}

XrResult two_call_string(uint32_t capacity, uint32_t* count, char* out, const std::string& s) {
  return two_call(capacity, count, out, s.size() + 1,
                  [&](char& c, std::size_t i) { c = i < s.size() ? s[i] : '\0'; });
}

// The structure of the given type in a next chain, or null.
template <class T>
const T* find_in_chain(const void* next, XrStructureType type) {
  for (auto* p = static_cast<const XrBaseInStructure*>(next); p; p = p->next)
    if (p->type == type) return reinterpret_cast<const T*>(p);
  return nullptr;
}

template <class T>
T* find_in_out_chain(void* next, XrStructureType type) {
  for (auto* p = static_cast<XrBaseOutStructure*>(next); p; p = p->next)
    if (p->type == type) return reinterpret_cast<T*>(p);
  return nullptr;
}

// The session of a session call: XR_ERROR_HANDLE_INVALID for an unknown one and
// XR_ERROR_SESSION_LOST once it is lost.
XrResult live_session(Id id, Session*& out) {
  auto it = rt.sessions.find(id);
  out = it == rt.sessions.end() ? nullptr : &it->second;
  if (!out) return XR_ERROR_HANDLE_INVALID;
  return out->lost ? XR_ERROR_SESSION_LOST : XR_SUCCESS;
}
XrResult live_session(XrSession handle, Session*& out) { return live_session(id_of(handle), out); }

Instance& instance_of(const Session& s) { return rt.instances.at(s.instance); }

// ---------------------------------------------------------------------------------------------
// Paths.

const std::string* path_name(const Instance& instance, XrPath path) {
  if (path == XR_NULL_PATH || path > instance.paths.size()) return nullptr;
  return &instance.paths[path - 1];
}

XrPath path_of(Instance& instance, const std::string& name) {
  auto it = std::find(instance.paths.begin(), instance.paths.end(), name);
  if (it == instance.paths.end()) it = instance.paths.insert(it, name);
  return static_cast<XrPath>(it - instance.paths.begin()) + 1;
}

XrResult string_to_path(XrInstance handle, const char* string, XrPath* path) {
  Instance* instance = find(rt.instances, handle);
  if (!instance) return XR_ERROR_HANDLE_INVALID;
  if (!string || !path) return XR_ERROR_VALIDATION_FAILURE;
  if (!well_formed_path(string)) return XR_ERROR_PATH_FORMAT_INVALID;
  *path = path_of(*instance, string);
  return XR_SUCCESS;
}

XrResult path_to_string(XrInstance handle, XrPath path, uint32_t capacity, uint32_t* count,
                        char* buffer) {
  Instance* instance = find(rt.instances, handle);
  if (!instance) return XR_ERROR_HANDLE_INVALID;
  const std::string* name = path_name(*instance, path);
  if (!name) return XR_ERROR_PATH_INVALID;
  return two_call_string(capacity, count, buffer, *name);
}

bool is_top_level_user_path(const std::string& p) {
  return p == "/user/hand/left" || p == "/user/hand/right" || p == "/user/head" ||
         p == "/user/gamepad" || p == "/user/treadmill";
}

// ---------------------------------------------------------------------------------------------
// Instance.

struct Extension {
  const char* name;
  uint32_t version;
};

std::vector<Extension> offered_extensions() {
  std::vector<Extension> offered{
      {XR_KHR_OPENGL_ENABLE_EXTENSION_NAME, XR_KHR_opengl_enable_SPEC_VERSION}};
  if (script().hand_tracking)
    offered.push_back({XR_EXT_HAND_TRACKING_EXTENSION_NAME, XR_EXT_hand_tracking_SPEC_VERSION});
  if (script().depth)
    offered.push_back({XR_KHR_COMPOSITION_LAYER_DEPTH_EXTENSION_NAME,
                       XR_KHR_composition_layer_depth_SPEC_VERSION});
  return offered;
}

XrResult enumerate_instance_extension_properties(const char* layer, uint32_t capacity,
                                                 uint32_t* count, XrExtensionProperties* out) {
  if (layer && *layer) return XR_ERROR_API_LAYER_NOT_PRESENT;
  const std::vector<Extension> offered = offered_extensions();
  return two_call_typed(capacity, count, out, offered.size(), XR_TYPE_EXTENSION_PROPERTIES,
                        [&](XrExtensionProperties& p, std::size_t i) {
                          copy_string(p.extensionName, offered[i].name);
                          p.extensionVersion = offered[i].version;
                        });
}

XrResult enumerate_api_layer_properties(uint32_t capacity, uint32_t* count,
                                        XrApiLayerProperties* out) {
  return two_call(capacity, count, out, 0, [](XrApiLayerProperties&, std::size_t) {});
}

XrResult create_instance(const XrInstanceCreateInfo* info, XrInstance* out) {
  if (!info || !out || info->type != XR_TYPE_INSTANCE_CREATE_INFO)
    return XR_ERROR_VALIDATION_FAILURE;
  if (!script().errors.empty()) return XR_ERROR_INITIALIZATION_FAILED;
  if (++rt.create_instance_calls <= script().unavailable) return XR_ERROR_RUNTIME_UNAVAILABLE;
  if (XR_VERSION_MAJOR(info->applicationInfo.apiVersion) != 1)
    return XR_ERROR_API_VERSION_UNSUPPORTED;
  if (info->applicationInfo.applicationName[0] == '\0') return XR_ERROR_NAME_INVALID;
  Instance instance;
  const std::vector<Extension> offered = offered_extensions();
  for (uint32_t i = 0; i < info->enabledExtensionCount; ++i) {
    const char* name = info->enabledExtensionNames[i];
    if (std::none_of(offered.begin(), offered.end(),
                     [&](const Extension& e) { return std::strcmp(e.name, name) == 0; }))
      return XR_ERROR_EXTENSION_NOT_PRESENT;
    if (!instance.enabled(name)) instance.extensions.push_back(name);
  }
  Instance& added = add(rt.instances, std::move(instance));
  std::string line = "instance " + std::to_string(++rt.instances_created);
  for (const std::string& e : added.extensions) line += " " + e;
  log_line("%s", line.c_str());
  *out = handle_of<XrInstance>(added.id);
  return XR_SUCCESS;
}

void destroy_session_objects(Session& s);

XrResult destroy_instance(XrInstance handle) {
  Instance* instance = find(rt.instances, handle);
  if (!instance) return XR_ERROR_HANDLE_INVALID;
  for (auto it = rt.sessions.begin(); it != rt.sessions.end();) {
    if (it->second.instance == instance->id) {
      destroy_session_objects(it->second);
      log_line("session_destroyed");
      it = rt.sessions.erase(it);
    } else {
      ++it;
    }
  }
  for (auto it = rt.action_sets.begin(); it != rt.action_sets.end();) {
    if (it->second.instance != instance->id) {
      ++it;
      continue;
    }
    std::erase_if(rt.actions, [&](const auto& a) { return a.second.set == it->first; });
    it = rt.action_sets.erase(it);
  }
  remove(rt.instances, instance->id);
  log_line("instance_destroyed");
  return XR_SUCCESS;
}

XrResult get_instance_properties(XrInstance handle, XrInstanceProperties* properties) {
  if (!find(rt.instances, handle)) return XR_ERROR_HANDLE_INVALID;
  if (!properties || properties->type != XR_TYPE_INSTANCE_PROPERTIES)
    return XR_ERROR_VALIDATION_FAILURE;
  properties->runtimeVersion = XR_MAKE_VERSION(0, 1, 0);
  copy_string(properties->runtimeName, "tsg test runtime");
  return XR_SUCCESS;
}

XrResult result_to_string(XrInstance handle, XrResult value, char* buffer) {
  if (!find(rt.instances, handle)) return XR_ERROR_HANDLE_INVALID;
  if (!buffer) return XR_ERROR_VALIDATION_FAILURE;
  std::snprintf(buffer, XR_MAX_RESULT_STRING_SIZE, "%s", result_string(value).c_str());
  return XR_SUCCESS;
}

XrResult structure_type_to_string(XrInstance handle, XrStructureType value, char* buffer) {
  if (!find(rt.instances, handle)) return XR_ERROR_HANDLE_INVALID;
  if (!buffer) return XR_ERROR_VALIDATION_FAILURE;
  const char* name = structure_type_name(value);
  if (name)
    std::snprintf(buffer, XR_MAX_STRUCTURE_NAME_SIZE, "%s", name);
  else
    std::snprintf(buffer, XR_MAX_STRUCTURE_NAME_SIZE, "XR_UNKNOWN_STRUCTURE_TYPE_%d",
                  static_cast<int>(value));
  return XR_SUCCESS;
}

XrResult poll_event(XrInstance handle, XrEventDataBuffer* buffer) {
  Instance* instance = find(rt.instances, handle);
  if (!instance) return XR_ERROR_HANDLE_INVALID;
  if (!buffer || buffer->type != XR_TYPE_EVENT_DATA_BUFFER) return XR_ERROR_VALIDATION_FAILURE;
  if (instance->events.empty()) return XR_EVENT_UNAVAILABLE;
  const Event e = instance->events.front();
  instance->events.pop_front();
  if (e.type == XR_TYPE_EVENT_DATA_SESSION_STATE_CHANGED) {
    const XrEventDataSessionStateChanged changed{e.type, nullptr, handle_of<XrSession>(e.session),
                                                 e.state, e.time};
    std::memcpy(buffer, &changed, sizeof changed);
  } else {
    const XrEventDataInteractionProfileChanged changed{e.type, nullptr,
                                                       handle_of<XrSession>(e.session)};
    std::memcpy(buffer, &changed, sizeof changed);
  }
  return XR_SUCCESS;
}

// ---------------------------------------------------------------------------------------------
// The system: one stereo headset.

XrResult system_of(XrInstance handle, XrSystemId system, Instance*& out) {
  out = find(rt.instances, handle);
  if (!out) return XR_ERROR_HANDLE_INVALID;
  return system == system_id ? XR_SUCCESS : XR_ERROR_SYSTEM_INVALID;
}

XrResult get_system(XrInstance handle, const XrSystemGetInfo* info, XrSystemId* system) {
  if (!find(rt.instances, handle)) return XR_ERROR_HANDLE_INVALID;
  if (!info || !system || info->type != XR_TYPE_SYSTEM_GET_INFO) return XR_ERROR_VALIDATION_FAILURE;
  if (++rt.get_system_calls <= script().no_hmd) return XR_ERROR_FORM_FACTOR_UNAVAILABLE;
  if (info->formFactor != XR_FORM_FACTOR_HEAD_MOUNTED_DISPLAY)
    return XR_ERROR_FORM_FACTOR_UNSUPPORTED;
  *system = system_id;
  return XR_SUCCESS;
}

XrResult get_system_properties(XrInstance handle, XrSystemId system, XrSystemProperties* p) {
  Instance* instance = nullptr;
  if (XrResult r = system_of(handle, system, instance); XR_FAILED(r)) return r;
  if (!p || p->type != XR_TYPE_SYSTEM_PROPERTIES) return XR_ERROR_VALIDATION_FAILURE;
  p->systemId = system_id;
  p->vendorId = 0;
  copy_string(p->systemName, "tsg test headset");
  p->graphicsProperties = {4096, 4096, XR_MIN_COMPOSITION_LAYERS_SUPPORTED};
  p->trackingProperties = {XR_TRUE, XR_TRUE};
  if (auto* hands = find_in_out_chain<XrSystemHandTrackingPropertiesEXT>(
          p->next, XR_TYPE_SYSTEM_HAND_TRACKING_PROPERTIES_EXT))
    hands->supportsHandTracking = script().hand_tracking ? XR_TRUE : XR_FALSE;
  return XR_SUCCESS;
}

XrResult enumerate_view_configurations(XrInstance handle, XrSystemId system, uint32_t capacity,
                                       uint32_t* count, XrViewConfigurationType* out) {
  Instance* instance = nullptr;
  if (XrResult r = system_of(handle, system, instance); XR_FAILED(r)) return r;
  return two_call(capacity, count, out, 1, [](XrViewConfigurationType& t, std::size_t) {
    t = XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO;
  });
}

XrResult get_view_configuration_properties(XrInstance handle, XrSystemId system,
                                           XrViewConfigurationType type,
                                           XrViewConfigurationProperties* p) {
  Instance* instance = nullptr;
  if (XrResult r = system_of(handle, system, instance); XR_FAILED(r)) return r;
  if (type != XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO)
    return XR_ERROR_VIEW_CONFIGURATION_TYPE_UNSUPPORTED;
  if (!p || p->type != XR_TYPE_VIEW_CONFIGURATION_PROPERTIES) return XR_ERROR_VALIDATION_FAILURE;
  p->viewConfigurationType = type;
  p->fovMutable = XR_FALSE;
  return XR_SUCCESS;
}

XrResult enumerate_view_configuration_views(XrInstance handle, XrSystemId system,
                                            XrViewConfigurationType type, uint32_t capacity,
                                            uint32_t* count, XrViewConfigurationView* out) {
  Instance* instance = nullptr;
  if (XrResult r = system_of(handle, system, instance); XR_FAILED(r)) return r;
  if (type != XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO)
    return XR_ERROR_VIEW_CONFIGURATION_TYPE_UNSUPPORTED;
  const uint32_t w = script().view_width, h = script().view_height;
  return two_call_typed(capacity, count, out, 2, XR_TYPE_VIEW_CONFIGURATION_VIEW,
                        [&](XrViewConfigurationView& v, std::size_t) {
                          v.recommendedImageRectWidth = w;
                          v.maxImageRectWidth = 2 * w;
                          v.recommendedImageRectHeight = h;
                          v.maxImageRectHeight = 2 * h;
                          v.recommendedSwapchainSampleCount = 1;
                          v.maxSwapchainSampleCount = 1;
                        });
}

XrResult enumerate_environment_blend_modes(XrInstance handle, XrSystemId system,
                                           XrViewConfigurationType type, uint32_t capacity,
                                           uint32_t* count, XrEnvironmentBlendMode* out) {
  Instance* instance = nullptr;
  if (XrResult r = system_of(handle, system, instance); XR_FAILED(r)) return r;
  if (type != XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO)
    return XR_ERROR_VIEW_CONFIGURATION_TYPE_UNSUPPORTED;
  return two_call(capacity, count, out, 1, [](XrEnvironmentBlendMode& m, std::size_t) {
    m = XR_ENVIRONMENT_BLEND_MODE_OPAQUE;
  });
}

XrResult get_opengl_graphics_requirements(XrInstance handle, XrSystemId system,
                                          XrGraphicsRequirementsOpenGLKHR* requirements) {
  Instance* instance = nullptr;
  if (XrResult r = system_of(handle, system, instance); XR_FAILED(r)) return r;
  if (!requirements || requirements->type != XR_TYPE_GRAPHICS_REQUIREMENTS_OPENGL_KHR)
    return XR_ERROR_VALIDATION_FAILURE;
  requirements->minApiVersionSupported = XR_MAKE_VERSION(4, 1, 0);
  requirements->maxApiVersionSupported = XR_MAKE_VERSION(4, 6, 0);
  instance->graphics_requirements_queried = true;
  return XR_SUCCESS;
}

// ---------------------------------------------------------------------------------------------
// Session states. Every change is queued as an event and logged; the running states are walked
// one at a time (SYNCHRONIZED, VISIBLE, FOCUSED), as OpenXR's state machine goes.

XrTime event_time(const Session& s) { return s.last_display_time ? s.last_display_time : now_ns(); }

void queue_state(Session& s, XrSessionState state) {
  s.state = state;
  instance_of(s).events.push_back(
      {XR_TYPE_EVENT_DATA_SESSION_STATE_CHANGED, s.id, state, event_time(s)});
  log_line("state %lld %s", static_cast<long long>(s.frame), state_name(state));
}

// From READY or a running state to a running state.
void step_to(Session& s, XrSessionState target) {
  while (s.state != target)
    queue_state(s, static_cast<XrSessionState>(s.state + (s.state < target ? 1 : -1)));
}

void request_exit(Session& s) {
  if (s.state < XR_SESSION_STATE_SYNCHRONIZED || s.state > XR_SESSION_STATE_FOCUSED) return;
  step_to(s, XR_SESSION_STATE_SYNCHRONIZED);
  queue_state(s, XR_SESSION_STATE_STOPPING);
}

// What the script says happens when a session reaches its frame s.frame; each frame event
// happens once per process.
void start_frame(Session& s) {
  for (FrameEvent& e : script().events) {
    if (e.done || e.frame != s.frame || s.lost) continue;
    e.done = true;
    switch (e.kind) {
      case FrameEvent::loss_pending:
        queue_state(s, XR_SESSION_STATE_LOSS_PENDING);
        s.lost = true;
        break;
      case FrameEvent::exit: request_exit(s); break;
      case FrameEvent::hide:
        s.hidden = true;
        s.hidden_until = e.frame + e.count;
        if (s.state == XR_SESSION_STATE_VISIBLE || s.state == XR_SESSION_STATE_FOCUSED)
          step_to(s, XR_SESSION_STATE_SYNCHRONIZED);
        break;
    }
  }
  if (s.hidden && s.frame >= s.hidden_until && !s.lost) {
    s.hidden = false;
    if (s.state == XR_SESSION_STATE_SYNCHRONIZED) step_to(s, XR_SESSION_STATE_FOCUSED);
  }
}

XrResult create_session(XrInstance handle, const XrSessionCreateInfo* info, XrSession* out) {
  Instance* instance = find(rt.instances, handle);
  if (!instance) return XR_ERROR_HANDLE_INVALID;
  if (!info || !out || info->type != XR_TYPE_SESSION_CREATE_INFO)
    return XR_ERROR_VALIDATION_FAILURE;
  if (info->systemId != system_id) return XR_ERROR_SYSTEM_INVALID;
  if (!instance->graphics_requirements_queried) return XR_ERROR_GRAPHICS_REQUIREMENTS_CALL_MISSING;
  auto* binding = find_in_chain<XrGraphicsBindingOpenGLXlibKHR>(
      info->next, XR_TYPE_GRAPHICS_BINDING_OPENGL_XLIB_KHR);
  if (!binding || !binding->glxContext) return XR_ERROR_GRAPHICS_DEVICE_INVALID;
  for (const auto& other : rt.sessions)
    if (other.second.instance == instance->id) return XR_ERROR_LIMIT_REACHED;  // one at a time
  Session& s = add(rt.sessions, Session{});
  s.instance = instance->id;
  log_line("session_created");
  queue_state(s, XR_SESSION_STATE_IDLE);
  queue_state(s, XR_SESSION_STATE_READY);
  *out = handle_of<XrSession>(s.id);
  return XR_SUCCESS;
}

XrResult begin_session(XrSession handle, const XrSessionBeginInfo* info) {
  Session* s = nullptr;
  if (XrResult r = live_session(handle, s); XR_FAILED(r)) return r;
  if (!info || info->type != XR_TYPE_SESSION_BEGIN_INFO) return XR_ERROR_VALIDATION_FAILURE;
  if (s->running) return XR_ERROR_SESSION_RUNNING;
  if (s->state != XR_SESSION_STATE_READY) return XR_ERROR_SESSION_NOT_READY;
  if (info->primaryViewConfigurationType != XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO)
    return XR_ERROR_VIEW_CONFIGURATION_TYPE_UNSUPPORTED;
  s->running = true;
  s->frame = s->waits = 0;
  s->first_display_time = 0;
  s->waited.reset();
  s->begun.reset();
  log_line("session_begun");
  step_to(*s, XR_SESSION_STATE_FOCUSED);
  start_frame(*s);
  return XR_SUCCESS;
}

XrResult end_session(XrSession handle) {
  Session* s = nullptr;
  if (XrResult r = live_session(handle, s); XR_FAILED(r)) return r;
  if (!s->running) return XR_ERROR_SESSION_NOT_RUNNING;
  if (s->state != XR_SESSION_STATE_STOPPING) return XR_ERROR_SESSION_NOT_STOPPING;
  s->running = s->hidden = false;
  log_line("session_ended");
  queue_state(*s, XR_SESSION_STATE_IDLE);
  queue_state(*s, XR_SESSION_STATE_EXITING);  // STOPPING only ever comes from an exit request
  return XR_SUCCESS;
}

XrResult request_exit_session(XrSession handle) {
  Session* s = nullptr;
  if (XrResult r = live_session(handle, s); XR_FAILED(r)) return r;
  if (!s->running) return XR_ERROR_SESSION_NOT_RUNNING;
  request_exit(*s);
  return XR_SUCCESS;
}

void destroy_swapchain_images(const Swapchain& swapchain) {
  if (gl_context_current()) delete_textures(swapchain.images);  // else left to the context
}

void destroy_session_objects(Session& s) {
  std::erase_if(rt.spaces, [&](const auto& o) { return o.second.session == s.id; });
  std::erase_if(rt.hand_trackers, [&](const auto& o) { return o.second.session == s.id; });
  std::erase_if(rt.swapchains, [&](const auto& o) {
    if (o.second.session != s.id) return false;
    destroy_swapchain_images(o.second);
    return true;
  });
  std::erase_if(instance_of(s).events, [&](const Event& e) { return e.session == s.id; });
}

XrResult destroy_session(XrSession handle) {
  Session* s = find(rt.sessions, handle);
  if (!s) return XR_ERROR_HANDLE_INVALID;
  destroy_session_objects(*s);
  remove(rt.sessions, s->id);
  log_line("session_destroyed");
  return XR_SUCCESS;
}

// ---------------------------------------------------------------------------------------------
// Spaces and views. LOCAL and STAGE are the room (floor at y = 0); VIEW is the head.

std::vector<XrReferenceSpaceType> reference_spaces() {
  std::vector<XrReferenceSpaceType> spaces{XR_REFERENCE_SPACE_TYPE_VIEW,
                                           XR_REFERENCE_SPACE_TYPE_LOCAL};
  if (script().stage) spaces.push_back(XR_REFERENCE_SPACE_TYPE_STAGE);
  return spaces;
}

bool offered_reference_space(XrReferenceSpaceType type) {
  const std::vector<XrReferenceSpaceType> spaces = reference_spaces();
  return std::find(spaces.begin(), spaces.end(), type) != spaces.end();
}

// The space's pose in the room, or none while it is not tracked (an action space whose action
// is not active or whose input has no pose in the script yet).
std::optional<XrPosef> pose_in_room(const Space& space) {
  if (!space.action)
    return compose(space.reference == XR_REFERENCE_SPACE_TYPE_VIEW ? head_pose() : identity_pose,
                   space.offset);
  const Session& s = rt.sessions.at(space.session);
  auto state = s.action_states.find({space.action, space.subaction});
  if (state == s.action_states.end() || !state->second.active) return std::nullopt;
  const XrPosef* input = script().pose_at(state->second.pose_source, s.frame);
  if (!input) return std::nullopt;
  return compose(*input, space.offset);
}

XrResult enumerate_reference_spaces(XrSession handle, uint32_t capacity, uint32_t* count,
                                    XrReferenceSpaceType* out) {
  Session* s = nullptr;
  if (XrResult r = live_session(handle, s); XR_FAILED(r)) return r;
  const std::vector<XrReferenceSpaceType> spaces = reference_spaces();
  return two_call(capacity, count, out, spaces.size(),
                  [&](XrReferenceSpaceType& t, std::size_t i) { t = spaces[i]; });
}

XrResult create_reference_space(XrSession handle, const XrReferenceSpaceCreateInfo* info,
                                XrSpace* out) {
  Session* s = nullptr;
  if (XrResult r = live_session(handle, s); XR_FAILED(r)) return r;
  if (!info || !out || info->type != XR_TYPE_REFERENCE_SPACE_CREATE_INFO)
    return XR_ERROR_VALIDATION_FAILURE;
  if (!offered_reference_space(info->referenceSpaceType))
    return XR_ERROR_REFERENCE_SPACE_UNSUPPORTED;
  if (!valid_pose(info->poseInReferenceSpace)) return XR_ERROR_POSE_INVALID;
  Space space;
  space.session = s->id;
  space.reference = info->referenceSpaceType;
  space.offset = info->poseInReferenceSpace;
  *out = handle_of<XrSpace>(add(rt.spaces, space).id);
  return XR_SUCCESS;
}

XrResult get_reference_space_bounds_rect(XrSession handle, XrReferenceSpaceType type,
                                         XrExtent2Df* bounds) {
  Session* s = nullptr;
  if (XrResult r = live_session(handle, s); XR_FAILED(r)) return r;
  if (!bounds) return XR_ERROR_VALIDATION_FAILURE;
  if (!offered_reference_space(type)) return XR_ERROR_REFERENCE_SPACE_UNSUPPORTED;
  if (type != XR_REFERENCE_SPACE_TYPE_STAGE) {
    *bounds = {0.0f, 0.0f};
    return XR_SPACE_BOUNDS_UNAVAILABLE;
  }
  *bounds = {2.0f, 2.0f};
  return XR_SUCCESS;
}

XrResult check_subaction(Instance& instance, const Action& action, XrPath subaction);

XrResult create_action_space(XrSession handle, const XrActionSpaceCreateInfo* info, XrSpace* out) {
  Session* s = nullptr;
  if (XrResult r = live_session(handle, s); XR_FAILED(r)) return r;
  if (!info || !out || info->type != XR_TYPE_ACTION_SPACE_CREATE_INFO)
    return XR_ERROR_VALIDATION_FAILURE;
  Action* action = find(rt.actions, info->action);
  if (!action) return XR_ERROR_HANDLE_INVALID;
  if (action->type != XR_ACTION_TYPE_POSE_INPUT) return XR_ERROR_ACTION_TYPE_MISMATCH;
  if (XrResult r = check_subaction(instance_of(*s), *action, info->subactionPath); XR_FAILED(r))
    return r;
  if (!valid_pose(info->poseInActionSpace)) return XR_ERROR_POSE_INVALID;
  Space space;
  space.session = s->id;
  space.action = action->id;
  space.subaction = info->subactionPath;
  space.offset = info->poseInActionSpace;
  *out = handle_of<XrSpace>(add(rt.spaces, space).id);
  return XR_SUCCESS;
}

// A space of a live session.
XrResult live_space(XrSpace handle, Space*& space, Session*& session) {
  space = find(rt.spaces, handle);
  if (!space) return XR_ERROR_HANDLE_INVALID;
  return live_session(space->session, session);
}

XrResult locate_space(XrSpace handle, XrSpace base_handle, XrTime time, XrSpaceLocation* location) {
  Space *space = nullptr, *base = nullptr;
  Session* s = nullptr;
  if (XrResult r = live_space(handle, space, s); XR_FAILED(r)) return r;
  if (XrResult r = live_space(base_handle, base, s); XR_FAILED(r)) return r;
  if (space->session != base->session) return XR_ERROR_VALIDATION_FAILURE;
  if (!location || location->type != XR_TYPE_SPACE_LOCATION) return XR_ERROR_VALIDATION_FAILURE;
  if (time <= 0) return XR_ERROR_TIME_INVALID;
  const std::optional<XrPosef> a = pose_in_room(*space), b = pose_in_room(*base);
  location->locationFlags = 0;
  location->pose = identity_pose;
  if (a && b) {
    location->pose = compose(inverse(*b), *a);
    location->locationFlags = XR_SPACE_LOCATION_POSITION_VALID_BIT |
                              XR_SPACE_LOCATION_ORIENTATION_VALID_BIT |
                              XR_SPACE_LOCATION_POSITION_TRACKED_BIT |
                              XR_SPACE_LOCATION_ORIENTATION_TRACKED_BIT;
  }
  if (auto* v = find_in_out_chain<XrSpaceVelocity>(location->next, XR_TYPE_SPACE_VELOCITY)) {
    v->velocityFlags = 0;
    v->linearVelocity = v->angularVelocity = {0.0f, 0.0f, 0.0f};
  }
  return XR_SUCCESS;
}

XrResult destroy_space(XrSpace handle) {
  Space* space = find(rt.spaces, handle);
  if (!space) return XR_ERROR_HANDLE_INVALID;
  remove(rt.spaces, space->id);
  return XR_SUCCESS;
}

XrResult locate_views(XrSession handle, const XrViewLocateInfo* info, XrViewState* state,
                      uint32_t capacity, uint32_t* count, XrView* views) {
  Session* s = nullptr;
  if (XrResult r = live_session(handle, s); XR_FAILED(r)) return r;
  if (!info || info->type != XR_TYPE_VIEW_LOCATE_INFO || !state ||
      state->type != XR_TYPE_VIEW_STATE)
    return XR_ERROR_VALIDATION_FAILURE;
  if (info->viewConfigurationType != XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO)
    return XR_ERROR_VIEW_CONFIGURATION_TYPE_UNSUPPORTED;
  if (info->displayTime <= 0) return XR_ERROR_TIME_INVALID;
  Space* base = find(rt.spaces, info->space);
  if (!base || base->session != s->id) return XR_ERROR_HANDLE_INVALID;
  const std::optional<XrPosef> base_pose = pose_in_room(*base);
  state->viewStateFlags = base_pose ? XR_VIEW_STATE_POSITION_VALID_BIT |
                                          XR_VIEW_STATE_ORIENTATION_VALID_BIT |
                                          XR_VIEW_STATE_POSITION_TRACKED_BIT |
                                          XR_VIEW_STATE_ORIENTATION_TRACKED_BIT
                                    : 0;
  const XrPosef to_base = base_pose ? inverse(*base_pose) : identity_pose;
  return two_call_typed(capacity, count, views, 2, XR_TYPE_VIEW, [&](XrView& v, std::size_t i) {
    const float side = i == 0 ? -0.5f : 0.5f;  // the left eye first, along the head's x
    const XrPosef eye = compose(head_pose(),
                                {{0.0f, 0.0f, 0.0f, 1.0f}, {side * script().ipd, 0, 0}});
    v.pose = compose(to_base, eye);
    v.fov = script().fov;
  });
}

// ---------------------------------------------------------------------------------------------
// Swapchains: OpenGL textures, three images taken round robin, one acquired at a time.

XrResult enumerate_swapchain_formats(XrSession handle, uint32_t capacity, uint32_t* count,
                                     int64_t* out) {
  Session* s = nullptr;
  if (XrResult r = live_session(handle, s); XR_FAILED(r)) return r;
  const std::vector<int64_t>& formats = swapchain_formats();
  return two_call(capacity, count, out, formats.size(),
                  [&](int64_t& f, std::size_t i) { f = formats[i]; });
}

XrResult create_swapchain(XrSession handle, const XrSwapchainCreateInfo* info, XrSwapchain* out) {
  Session* s = nullptr;
  if (XrResult r = live_session(handle, s); XR_FAILED(r)) return r;
  if (!info || !out || info->type != XR_TYPE_SWAPCHAIN_CREATE_INFO)
    return XR_ERROR_VALIDATION_FAILURE;
  const std::vector<int64_t>& formats = swapchain_formats();
  if (std::find(formats.begin(), formats.end(), info->format) == formats.end())
    return XR_ERROR_SWAPCHAIN_FORMAT_UNSUPPORTED;
  if (info->createFlags & XR_SWAPCHAIN_CREATE_PROTECTED_CONTENT_BIT || info->sampleCount != 1 ||
      info->faceCount != 1 || info->arraySize != 1 || info->mipCount < 1)
    return XR_ERROR_FEATURE_UNSUPPORTED;
  if (info->width < 1 || info->height < 1 || info->width > 4096 || info->height > 4096)
    return XR_ERROR_VALIDATION_FAILURE;
  if (!gl_context_current()) {
    std::fprintf(stderr, "tsg test runtime: xrCreateSwapchain: no OpenGL context is current\n");
    return XR_ERROR_RUNTIME_FAILURE;
  }
  Swapchain swapchain;
  swapchain.session = s->id;
  swapchain.format = info->format;
  swapchain.width = info->width;
  swapchain.height = info->height;
  swapchain.images = create_textures(info->format, info->width, info->height, info->mipCount, 3);
  *out = handle_of<XrSwapchain>(add(rt.swapchains, std::move(swapchain)).id);
  return XR_SUCCESS;
}

XrResult destroy_swapchain(XrSwapchain handle) {
  Swapchain* swapchain = find(rt.swapchains, handle);
  if (!swapchain) return XR_ERROR_HANDLE_INVALID;
  destroy_swapchain_images(*swapchain);
  remove(rt.swapchains, swapchain->id);
  return XR_SUCCESS;
}

// A swapchain of a live session.
XrResult live_swapchain(XrSwapchain handle, Swapchain*& swapchain) {
  swapchain = find(rt.swapchains, handle);
  if (!swapchain) return XR_ERROR_HANDLE_INVALID;
  Session* s = nullptr;
  return live_session(swapchain->session, s);
}

XrResult enumerate_swapchain_images(XrSwapchain handle, uint32_t capacity, uint32_t* count,
                                    XrSwapchainImageBaseHeader* out) {
  Swapchain* swapchain = nullptr;
  if (XrResult r = live_swapchain(handle, swapchain); XR_FAILED(r)) return r;
  auto* images = reinterpret_cast<XrSwapchainImageOpenGLKHR*>(out);
  return two_call_typed(
      capacity, count, images, swapchain->images.size(), XR_TYPE_SWAPCHAIN_IMAGE_OPENGL_KHR,
      [&](XrSwapchainImageOpenGLKHR& image, std::size_t i) { image.image = swapchain->images[i]; });
}

XrResult acquire_swapchain_image(XrSwapchain handle, const XrSwapchainImageAcquireInfo* info,
                                 uint32_t* index) {
  Swapchain* swapchain = nullptr;
  if (XrResult r = live_swapchain(handle, swapchain); XR_FAILED(r)) return r;
  if (!index || (info && info->type != XR_TYPE_SWAPCHAIN_IMAGE_ACQUIRE_INFO))
    return XR_ERROR_VALIDATION_FAILURE;
  if (swapchain->acquired) return XR_ERROR_CALL_ORDER_INVALID;
  *index = swapchain->next;
  swapchain->acquired = swapchain->next;
  swapchain->waited = false;
  swapchain->next = (swapchain->next + 1) % swapchain->images.size();
  return XR_SUCCESS;
}

XrResult wait_swapchain_image(XrSwapchain handle, const XrSwapchainImageWaitInfo* info) {
  Swapchain* swapchain = nullptr;
  if (XrResult r = live_swapchain(handle, swapchain); XR_FAILED(r)) return r;
  if (!info || info->type != XR_TYPE_SWAPCHAIN_IMAGE_WAIT_INFO) return XR_ERROR_VALIDATION_FAILURE;
  if (!swapchain->acquired || swapchain->waited) return XR_ERROR_CALL_ORDER_INVALID;
  swapchain->waited = true;
  return XR_SUCCESS;
}

XrResult release_swapchain_image(XrSwapchain handle, const XrSwapchainImageReleaseInfo* info) {
  Swapchain* swapchain = nullptr;
  if (XrResult r = live_swapchain(handle, swapchain); XR_FAILED(r)) return r;
  if (info && info->type != XR_TYPE_SWAPCHAIN_IMAGE_RELEASE_INFO)
    return XR_ERROR_VALIDATION_FAILURE;
  if (!swapchain->acquired || !swapchain->waited) return XR_ERROR_CALL_ORDER_INVALID;
  swapchain->released = swapchain->acquired;
  swapchain->acquired.reset();
  return XR_SUCCESS;
}

// ---------------------------------------------------------------------------------------------
// Frames.

// The sleep that `pace on` asks for, taken by the entry point after it lets go of the mutex.
thread_local std::optional<std::chrono::steady_clock::time_point> pace_until;

XrResult wait_frame(XrSession handle, const XrFrameWaitInfo* info, XrFrameState* state) {
  Session* s = nullptr;
  if (XrResult r = live_session(handle, s); XR_FAILED(r)) return r;
  if ((info && info->type != XR_TYPE_FRAME_WAIT_INFO) || !state ||
      state->type != XR_TYPE_FRAME_STATE)
    return XR_ERROR_VALIDATION_FAILURE;
  if (!s->running) return XR_ERROR_SESSION_NOT_RUNNING;
  const int64_t period = period_ns();
  if (s->waits == 0) {
    s->pace_start = std::chrono::steady_clock::now();
    s->first_display_time = now_ns() + period;
  }
  const XrTime display = s->first_display_time + frame_offset_ns(s->waits);
  if (script().pace)
    pace_until = s->pace_start + std::chrono::nanoseconds(frame_offset_ns(s->waits));
  ++s->waits;
  s->waited = s->last_display_time = display;
  state->predictedDisplayTime = display;
  state->predictedDisplayPeriod = period;
  state->shouldRender = !s->hidden && (s->state == XR_SESSION_STATE_VISIBLE ||
                                       s->state == XR_SESSION_STATE_FOCUSED);
  return XR_SUCCESS;
}

XrResult begin_frame(XrSession handle, const XrFrameBeginInfo* info) {
  Session* s = nullptr;
  if (XrResult r = live_session(handle, s); XR_FAILED(r)) return r;
  if (info && info->type != XR_TYPE_FRAME_BEGIN_INFO) return XR_ERROR_VALIDATION_FAILURE;
  if (!s->running) return XR_ERROR_SESSION_NOT_RUNNING;
  if (!s->waited) return XR_ERROR_CALL_ORDER_INVALID;
  const bool discarded = s->begun.has_value();
  s->begun = s->waited;
  s->waited.reset();
  return discarded ? XR_FRAME_DISCARDED : XR_SUCCESS;
}

// A swapchain image in a layer: known, of this session, released and not acquired again, of
// the kind (color or depth) the layer needs, the rectangle inside it.
XrResult check_sub_image(const Session& s, const XrSwapchainSubImage& sub, bool color,
                         const Swapchain*& out) {
  out = find(rt.swapchains, sub.swapchain);
  if (!out || out->session != s.id || !out->released || out->acquired ||
      is_color_format(out->format) != color)
    return XR_ERROR_LAYER_INVALID;
  const XrRect2Di& r = sub.imageRect;
  if (r.offset.x < 0 || r.offset.y < 0 || r.extent.width < 1 || r.extent.height < 1 ||
      r.offset.x + r.extent.width > static_cast<int32_t>(out->width) ||
      r.offset.y + r.extent.height > static_cast<int32_t>(out->height))
    return XR_ERROR_SWAPCHAIN_RECT_INVALID;
  if (sub.imageArrayIndex != 0) return XR_ERROR_VALIDATION_FAILURE;
  return XR_SUCCESS;
}

XrResult check_layer_space(const Session& s, XrSpace handle) {
  const Space* space = find(rt.spaces, handle);
  return space && space->session == s.id ? XR_SUCCESS : XR_ERROR_HANDLE_INVALID;
}

XrResult check_layer(const Session& s, const XrCompositionLayerBaseHeader* layer) {
  if (!layer) return XR_ERROR_LAYER_INVALID;
  const Swapchain* swapchain = nullptr;
  if (layer->type == XR_TYPE_COMPOSITION_LAYER_PROJECTION) {
    auto* projection = reinterpret_cast<const XrCompositionLayerProjection*>(layer);
    if (projection->viewCount != 2 || !projection->views) return XR_ERROR_LAYER_INVALID;
    if (XrResult r = check_layer_space(s, projection->space); XR_FAILED(r)) return r;
    for (uint32_t v = 0; v < 2; ++v) {
      const XrCompositionLayerProjectionView& view = projection->views[v];
      if (view.type != XR_TYPE_COMPOSITION_LAYER_PROJECTION_VIEW)
        return XR_ERROR_VALIDATION_FAILURE;
      if (XrResult r = check_sub_image(s, view.subImage, true, swapchain); XR_FAILED(r)) return r;
      if (auto* depth = find_in_chain<XrCompositionLayerDepthInfoKHR>(
              view.next, XR_TYPE_COMPOSITION_LAYER_DEPTH_INFO_KHR))
        if (XrResult r = check_sub_image(s, depth->subImage, false, swapchain); XR_FAILED(r))
          return r;
    }
    return XR_SUCCESS;
  }
  if (layer->type == XR_TYPE_COMPOSITION_LAYER_QUAD) {
    auto* quad = reinterpret_cast<const XrCompositionLayerQuad*>(layer);
    if (XrResult r = check_layer_space(s, quad->space); XR_FAILED(r)) return r;
    return check_sub_image(s, quad->subImage, true, swapchain);
  }
  return XR_ERROR_LAYER_INVALID;
}

// The released image of a view, read back when a context is current.
std::optional<Picture> read_view(const XrSwapchainSubImage& sub) {
  if (!gl_context_current()) return std::nullopt;
  const Swapchain& swapchain = rt.swapchains.at(id_of(sub.swapchain));
  const XrRect2Di& r = sub.imageRect;
  return read_rect(swapchain.images[*swapchain.released], swapchain.width, swapchain.height,
                   r.offset.x, r.offset.y, static_cast<uint32_t>(r.extent.width),
                   static_cast<uint32_t>(r.extent.height));
}

// Logs the frame's layers and writes the frame's captures.
void record_frame(const Session& s, const XrFrameEndInfo& info) {
  const long long frame = s.frame;
  log_line("frame %lld layers %u", frame, info.layerCount);
  std::optional<Picture> captured[2];
  bool projected = false;
  for (uint32_t i = 0; i < info.layerCount; ++i) {
    const XrCompositionLayerBaseHeader* layer = info.layers[i];
    if (layer->type == XR_TYPE_COMPOSITION_LAYER_QUAD) {
      auto* quad = reinterpret_cast<const XrCompositionLayerQuad*>(layer);
      log_line("quad %lld width_m %g height_m %g", frame, static_cast<double>(quad->size.width),
               static_cast<double>(quad->size.height));
      continue;
    }
    auto* projection = reinterpret_cast<const XrCompositionLayerProjection*>(layer);
    for (uint32_t v = 0; v < 2; ++v) {
      const XrCompositionLayerProjectionView& view = projection->views[v];
      std::optional<Picture> picture = read_view(view.subImage);
      const bool depth = find_in_chain<XrCompositionLayerDepthInfoKHR>(
                             view.next, XR_TYPE_COMPOSITION_LAYER_DEPTH_INFO_KHR) != nullptr;
      log_line("projection %lld %u nonblank %.6f depth %d width %d height %d", frame, v,
               picture ? nonblank_fraction(*picture) : -1.0, depth ? 1 : 0,
               view.subImage.imageRect.extent.width, view.subImage.imageRect.extent.height);
      if (!projected) captured[v] = std::move(picture);
    }
    projected = true;
  }
  for (Capture& c : script().captures) {
    if (c.done || c.frame != s.frame) continue;
    c.done = true;
    if (!captured[0] || !captured[1])
      std::fprintf(stderr, "tsg test runtime: capture at frame %lld: no projection layer read\n",
                   frame);
    else if (!write_ppm(c.file, *captured[0], *captured[1]))
      std::fprintf(stderr, "tsg test runtime: cannot write the capture %s\n", c.file.c_str());
  }
}

XrResult end_frame(XrSession handle, const XrFrameEndInfo* info) {
  Session* s = nullptr;
  if (XrResult r = live_session(handle, s); XR_FAILED(r)) return r;
  if (!info || info->type != XR_TYPE_FRAME_END_INFO) return XR_ERROR_VALIDATION_FAILURE;
  if (!s->running) return XR_ERROR_SESSION_NOT_RUNNING;
  if (!s->begun) return XR_ERROR_CALL_ORDER_INVALID;
  if (info->displayTime != *s->begun) return XR_ERROR_TIME_INVALID;
  if (info->environmentBlendMode != XR_ENVIRONMENT_BLEND_MODE_OPAQUE)
    return XR_ERROR_ENVIRONMENT_BLEND_MODE_UNSUPPORTED;
  if (info->layerCount > XR_MIN_COMPOSITION_LAYERS_SUPPORTED) return XR_ERROR_LAYER_LIMIT_EXCEEDED;
  if (info->layerCount > 0 && !info->layers) return XR_ERROR_LAYER_INVALID;
  for (uint32_t i = 0; i < info->layerCount; ++i)
    if (XrResult r = check_layer(*s, info->layers[i]); XR_FAILED(r)) return r;
  record_frame(*s, *info);
  s->begun.reset();
  ++s->frame;
  start_frame(*s);
  return XR_SUCCESS;
}

// ---------------------------------------------------------------------------------------------
// Actions. Bindings are suggested per interaction profile; the current profile is the script's,
// once the app has suggested bindings for it. An action's state is what the script sets on the
// inputs it is bound to there.

const std::vector<std::string>& simple_controller_paths() {
  static const std::vector<std::string> paths = [] {
    std::vector<std::string> p;
    for (const char* hand : {"/user/hand/left", "/user/hand/right"}) {
      for (const char* input : {"select/click", "menu/click", "grip/pose", "aim/pose"})
        p.push_back(std::string(hand) + "/input/" + input);
      p.push_back(std::string(hand) + "/output/haptic");
    }
    return p;
  }();
  return paths;
}

constexpr const char* simple_controller = "/interaction_profiles/khr/simple_controller";

// A binding path of the simple controller, with its component when the app left it out (the
// runtime's choice, as OpenXR allows): "…/input/select" is "…/input/select/click". Empty when
// the controller has no such input.
std::string simple_controller_binding(const std::string& path) {
  const std::vector<std::string>& known = simple_controller_paths();
  for (const std::string& candidate : {path, path + "/click", path + "/pose"})
    if (std::find(known.begin(), known.end(), candidate) != known.end()) return candidate;
  return "";
}

const std::vector<Binding>* current_bindings(const Instance& instance) {
  auto it = instance.bindings.find(script().profile);
  return it == instance.bindings.end() ? nullptr : &it->second;
}

bool attached(const Session& s, Id set) {
  return std::find(s.action_sets.begin(), s.action_sets.end(), set) != s.action_sets.end();
}

// The paths an action is bound to in the current profile, under the top-level path `under`
// (all when empty).
std::vector<std::string> bound_sources(const Instance& instance, const Action& action,
                                       const std::string& under) {
  std::vector<std::string> sources;
  if (const std::vector<Binding>* bindings = current_bindings(instance))
    for (const Binding& b : *bindings)
      if (b.action == action.id && (under.empty() || b.path.rfind(under + "/", 0) == 0))
        sources.push_back(b.path);
  return sources;
}

bool valid_name(const char* name) { return name[0] && well_formed_path(std::string("/") + name); }

XrResult create_action_set(XrInstance handle, const XrActionSetCreateInfo* info, XrActionSet* out) {
  Instance* instance = find(rt.instances, handle);
  if (!instance) return XR_ERROR_HANDLE_INVALID;
  if (!info || !out || info->type != XR_TYPE_ACTION_SET_CREATE_INFO)
    return XR_ERROR_VALIDATION_FAILURE;
  if (!valid_name(info->actionSetName)) return XR_ERROR_PATH_FORMAT_INVALID;
  if (!info->localizedActionSetName[0]) return XR_ERROR_LOCALIZED_NAME_INVALID;
  for (const auto& [id, set] : rt.action_sets) {
    if (set.instance != instance->id) continue;
    if (set.name == info->actionSetName) return XR_ERROR_NAME_DUPLICATED;
    if (set.localized == info->localizedActionSetName) return XR_ERROR_LOCALIZED_NAME_DUPLICATED;
  }
  ActionSet set;
  set.instance = instance->id;
  set.name = info->actionSetName;
  set.localized = info->localizedActionSetName;
  *out = handle_of<XrActionSet>(add(rt.action_sets, set).id);
  return XR_SUCCESS;
}

XrResult destroy_action_set(XrActionSet handle) {
  ActionSet* set = find(rt.action_sets, handle);
  if (!set) return XR_ERROR_HANDLE_INVALID;
  std::erase_if(rt.actions, [&](const auto& a) { return a.second.set == set->id; });
  remove(rt.action_sets, set->id);
  return XR_SUCCESS;
}

XrResult create_action(XrActionSet handle, const XrActionCreateInfo* info, XrAction* out) {
  ActionSet* set = find(rt.action_sets, handle);
  if (!set) return XR_ERROR_HANDLE_INVALID;
  if (!info || !out || info->type != XR_TYPE_ACTION_CREATE_INFO ||
      (info->countSubactionPaths > 0 && !info->subactionPaths))
    return XR_ERROR_VALIDATION_FAILURE;
  if (set->attached) return XR_ERROR_ACTIONSETS_ALREADY_ATTACHED;
  if (!valid_name(info->actionName)) return XR_ERROR_PATH_FORMAT_INVALID;
  if (!info->localizedActionName[0]) return XR_ERROR_LOCALIZED_NAME_INVALID;
  for (const auto& [id, a] : rt.actions) {
    if (a.set != set->id) continue;
    if (a.name == info->actionName) return XR_ERROR_NAME_DUPLICATED;
    if (a.localized == info->localizedActionName) return XR_ERROR_LOCALIZED_NAME_DUPLICATED;
  }
  switch (info->actionType) {
    case XR_ACTION_TYPE_BOOLEAN_INPUT:
    case XR_ACTION_TYPE_FLOAT_INPUT:
    case XR_ACTION_TYPE_VECTOR2F_INPUT:
    case XR_ACTION_TYPE_POSE_INPUT:
    case XR_ACTION_TYPE_VIBRATION_OUTPUT: break;
    default: return XR_ERROR_VALIDATION_FAILURE;
  }
  Instance& instance = rt.instances.at(set->instance);
  Action action;
  action.set = set->id;
  action.name = info->actionName;
  action.localized = info->localizedActionName;
  action.type = info->actionType;
  for (uint32_t i = 0; i < info->countSubactionPaths; ++i) {
    const std::string* name = path_name(instance, info->subactionPaths[i]);
    if (!name) return XR_ERROR_PATH_INVALID;
    if (!is_top_level_user_path(*name)) return XR_ERROR_PATH_UNSUPPORTED;
    action.subactions.push_back(info->subactionPaths[i]);
  }
  *out = handle_of<XrAction>(add(rt.actions, std::move(action)).id);
  return XR_SUCCESS;
}

XrResult destroy_action(XrAction handle) {
  Action* action = find(rt.actions, handle);
  if (!action) return XR_ERROR_HANDLE_INVALID;
  remove(rt.actions, action->id);
  return XR_SUCCESS;
}

XrResult suggest_interaction_profile_bindings(
    XrInstance handle, const XrInteractionProfileSuggestedBinding* suggested) {
  Instance* instance = find(rt.instances, handle);
  if (!instance) return XR_ERROR_HANDLE_INVALID;
  if (!suggested || suggested->type != XR_TYPE_INTERACTION_PROFILE_SUGGESTED_BINDING ||
      suggested->countSuggestedBindings == 0 || !suggested->suggestedBindings)
    return XR_ERROR_VALIDATION_FAILURE;
  const std::string* profile = path_name(*instance, suggested->interactionProfile);
  if (!profile) return XR_ERROR_PATH_INVALID;
  if (profile->rfind("/interaction_profiles/", 0) != 0) return XR_ERROR_PATH_UNSUPPORTED;
  if (instance->action_sets_attached) return XR_ERROR_ACTIONSETS_ALREADY_ATTACHED;
  std::vector<Binding> bindings;
  for (uint32_t i = 0; i < suggested->countSuggestedBindings; ++i) {
    const XrActionSuggestedBinding& b = suggested->suggestedBindings[i];
    const Action* action = find(rt.actions, b.action);
    if (!action || rt.action_sets.at(action->set).instance != instance->id)
      return XR_ERROR_HANDLE_INVALID;
    const std::string* path = path_name(*instance, b.binding);
    if (!path) return XR_ERROR_PATH_INVALID;
    std::string binding = *path;
    if (*profile == simple_controller) {  // the one profile this runtime knows; others as given
      binding = simple_controller_binding(*path);
      if (binding.empty()) return XR_ERROR_PATH_UNSUPPORTED;
    }
    bindings.push_back({action->id, binding});
  }
  instance->bindings[*profile] = std::move(bindings);
  return XR_SUCCESS;
}

XrResult attach_session_action_sets(XrSession handle, const XrSessionActionSetsAttachInfo* info) {
  Session* s = nullptr;
  if (XrResult r = live_session(handle, s); XR_FAILED(r)) return r;
  if (!info || info->type != XR_TYPE_SESSION_ACTION_SETS_ATTACH_INFO ||
      info->countActionSets == 0 || !info->actionSets)
    return XR_ERROR_VALIDATION_FAILURE;
  if (!s->action_sets.empty()) return XR_ERROR_ACTIONSETS_ALREADY_ATTACHED;
  std::vector<Id> sets;
  for (uint32_t i = 0; i < info->countActionSets; ++i) {
    ActionSet* set = find(rt.action_sets, info->actionSets[i]);
    if (!set || set->instance != s->instance) return XR_ERROR_HANDLE_INVALID;
    sets.push_back(set->id);
  }
  for (Id set : sets) rt.action_sets.at(set).attached = true;
  s->action_sets = sets;
  Instance& instance = instance_of(*s);
  instance.action_sets_attached = true;
  if (current_bindings(instance))
    instance.events.push_back(
        {XR_TYPE_EVENT_DATA_INTERACTION_PROFILE_CHANGED, s->id, s->state, event_time(*s)});
  return XR_SUCCESS;
}

XrResult get_current_interaction_profile(XrSession handle, XrPath top_level_user_path,
                                         XrInteractionProfileState* state) {
  Session* s = nullptr;
  if (XrResult r = live_session(handle, s); XR_FAILED(r)) return r;
  if (!state || state->type != XR_TYPE_INTERACTION_PROFILE_STATE)
    return XR_ERROR_VALIDATION_FAILURE;
  if (s->action_sets.empty()) return XR_ERROR_ACTIONSET_NOT_ATTACHED;
  Instance& instance = instance_of(*s);
  const std::string* user = path_name(instance, top_level_user_path);
  if (!user) return XR_ERROR_PATH_INVALID;
  if (!is_top_level_user_path(*user)) return XR_ERROR_PATH_UNSUPPORTED;
  const bool hand = *user == "/user/hand/left" || *user == "/user/hand/right";
  state->interactionProfile = hand && current_bindings(instance)
                                  ? path_of(instance, script().profile)
                                  : XR_NULL_PATH;
  return XR_SUCCESS;
}

// The action's state in one subaction slot, from its bound inputs that the active action sets
// let through.
ActionState sync_state(const Session& s, const Action& action, XrPath slot,
                       const std::vector<XrPath>& active_under) {
  const Instance& instance = rt.instances.at(s.instance);
  ActionState state;
  const std::string* under = path_name(instance, slot);
  for (const std::string& source : bound_sources(instance, action, under ? *under : "")) {
    const bool let_through = std::any_of(active_under.begin(), active_under.end(), [&](XrPath p) {
      const std::string* top = path_name(instance, p);
      return !top || source.rfind(*top + "/", 0) == 0;
    });
    if (!let_through) continue;
    const float value = script().input_at(source, s.frame);
    if (!state.active) state.pose_source = source;  // a pose action follows its first input
    if (action.type == XR_ACTION_TYPE_BOOLEAN_INPUT)
      state.value = std::max(state.value, value >= 0.5f ? 1.0f : 0.0f);
    else if (std::abs(value) > std::abs(state.value))
      state.value = value;  // the largest magnitude, as OpenXR combines float inputs
    state.active = true;
  }
  return state;
}

XrResult sync_actions(XrSession handle, const XrActionsSyncInfo* info) {
  Session* s = nullptr;
  if (XrResult r = live_session(handle, s); XR_FAILED(r)) return r;
  if (!info || info->type != XR_TYPE_ACTIONS_SYNC_INFO ||
      (info->countActiveActionSets > 0 && !info->activeActionSets))
    return XR_ERROR_VALIDATION_FAILURE;
  if (s->action_sets.empty()) return XR_ERROR_ACTIONSET_NOT_ATTACHED;
  Instance& instance = instance_of(*s);
  std::map<Id, std::vector<XrPath>> active;  // per action set, the subaction paths let through
  for (uint32_t i = 0; i < info->countActiveActionSets; ++i) {
    const XrActiveActionSet& a = info->activeActionSets[i];
    if (!attached(*s, id_of(a.actionSet))) return XR_ERROR_ACTIONSET_NOT_ATTACHED;
    if (a.subactionPath != XR_NULL_PATH && !path_name(instance, a.subactionPath))
      return XR_ERROR_PATH_INVALID;
    active[id_of(a.actionSet)].push_back(a.subactionPath);
  }
  const bool focused = s->state == XR_SESSION_STATE_FOCUSED;
  const XrTime time = event_time(*s);
  for (const auto& [id, action] : rt.actions) {
    if (!attached(*s, action.set)) continue;
    std::vector<XrPath> slots{XR_NULL_PATH};
    slots.insert(slots.end(), action.subactions.begin(), action.subactions.end());
    auto set = active.find(action.set);
    for (XrPath slot : slots) {
      ActionState next;
      if (focused && set != active.end()) next = sync_state(*s, action, slot, set->second);
      ActionState& state = s->action_states[{id, slot}];
      next.changed = next.active && state.active && next.value != state.value;
      next.last_change = next.changed || (next.active && !state.active) ? time : state.last_change;
      state = next;
    }
  }
  return focused ? XR_SUCCESS : XR_SESSION_NOT_FOCUSED;
}

XrResult check_subaction(Instance& instance, const Action& action, XrPath subaction) {
  if (subaction == XR_NULL_PATH) return XR_SUCCESS;
  if (!path_name(instance, subaction)) return XR_ERROR_PATH_INVALID;
  return std::find(action.subactions.begin(), action.subactions.end(), subaction) ==
                 action.subactions.end()
             ? XR_ERROR_PATH_UNSUPPORTED
             : XR_SUCCESS;
}

// The action of an action call on a session: attached, of the right type, the subaction path
// one of its own.
XrResult session_action(const Session& s, XrAction handle, XrActionType type, XrPath subaction,
                        Action*& out) {
  out = find(rt.actions, handle);
  if (!out) return XR_ERROR_HANDLE_INVALID;
  if (!attached(s, out->set)) return XR_ERROR_ACTIONSET_NOT_ATTACHED;
  if (out->type != type) return XR_ERROR_ACTION_TYPE_MISMATCH;
  return check_subaction(rt.instances.at(s.instance), *out, subaction);
}

XrResult action_state(XrSession handle, const XrActionStateGetInfo* info, XrActionType type,
                      ActionState& out) {
  Session* s = nullptr;
  if (XrResult r = live_session(handle, s); XR_FAILED(r)) return r;
  if (!info || info->type != XR_TYPE_ACTION_STATE_GET_INFO) return XR_ERROR_VALIDATION_FAILURE;
  Action* action = nullptr;
  if (XrResult r = session_action(*s, info->action, type, info->subactionPath, action);
      XR_FAILED(r))
    return r;
  auto it = s->action_states.find({action->id, info->subactionPath});
  out = it == s->action_states.end() ? ActionState{} : it->second;
  return XR_SUCCESS;
}

XrResult get_action_state_boolean(XrSession handle, const XrActionStateGetInfo* info,
                                  XrActionStateBoolean* state) {
  if (!state || state->type != XR_TYPE_ACTION_STATE_BOOLEAN) return XR_ERROR_VALIDATION_FAILURE;
  ActionState a;
  if (XrResult r = action_state(handle, info, XR_ACTION_TYPE_BOOLEAN_INPUT, a); XR_FAILED(r))
    return r;
  state->currentState = a.value != 0.0f ? XR_TRUE : XR_FALSE;
  state->changedSinceLastSync = a.changed ? XR_TRUE : XR_FALSE;
  state->lastChangeTime = a.last_change;
  state->isActive = a.active ? XR_TRUE : XR_FALSE;
  return XR_SUCCESS;
}

XrResult get_action_state_float(XrSession handle, const XrActionStateGetInfo* info,
                                XrActionStateFloat* state) {
  if (!state || state->type != XR_TYPE_ACTION_STATE_FLOAT) return XR_ERROR_VALIDATION_FAILURE;
  ActionState a;
  if (XrResult r = action_state(handle, info, XR_ACTION_TYPE_FLOAT_INPUT, a); XR_FAILED(r))
    return r;
  state->currentState = a.value;
  state->changedSinceLastSync = a.changed ? XR_TRUE : XR_FALSE;
  state->lastChangeTime = a.last_change;
  state->isActive = a.active ? XR_TRUE : XR_FALSE;
  return XR_SUCCESS;
}

XrResult get_action_state_pose(XrSession handle, const XrActionStateGetInfo* info,
                               XrActionStatePose* state) {
  if (!state || state->type != XR_TYPE_ACTION_STATE_POSE) return XR_ERROR_VALIDATION_FAILURE;
  ActionState a;
  if (XrResult r = action_state(handle, info, XR_ACTION_TYPE_POSE_INPUT, a); XR_FAILED(r)) return r;
  state->isActive = a.active ? XR_TRUE : XR_FALSE;
  return XR_SUCCESS;
}

XrResult enumerate_bound_sources_for_action(XrSession handle,
                                            const XrBoundSourcesForActionEnumerateInfo* info,
                                            uint32_t capacity, uint32_t* count, XrPath* out) {
  Session* s = nullptr;
  if (XrResult r = live_session(handle, s); XR_FAILED(r)) return r;
  if (!info || info->type != XR_TYPE_BOUND_SOURCES_FOR_ACTION_ENUMERATE_INFO)
    return XR_ERROR_VALIDATION_FAILURE;
  Action* action = find(rt.actions, info->action);
  if (!action) return XR_ERROR_HANDLE_INVALID;
  if (!attached(*s, action->set)) return XR_ERROR_ACTIONSET_NOT_ATTACHED;
  Instance& instance = instance_of(*s);
  const std::vector<std::string> sources = bound_sources(instance, *action, "");
  return two_call(capacity, count, out, sources.size(),
                  [&](XrPath& p, std::size_t i) { p = path_of(instance, sources[i]); });
}

XrResult get_input_source_localized_name(XrSession handle,
                                         const XrInputSourceLocalizedNameGetInfo* info,
                                         uint32_t capacity, uint32_t* count, char* buffer) {
  Session* s = nullptr;
  if (XrResult r = live_session(handle, s); XR_FAILED(r)) return r;
  if (!info || info->type != XR_TYPE_INPUT_SOURCE_LOCALIZED_NAME_GET_INFO ||
      info->whichComponents == 0)
    return XR_ERROR_VALIDATION_FAILURE;
  if (s->action_sets.empty()) return XR_ERROR_ACTIONSET_NOT_ATTACHED;
  const std::string* name = path_name(instance_of(*s), info->sourcePath);
  if (!name) return XR_ERROR_PATH_INVALID;
  return two_call_string(capacity, count, buffer, *name);  // the path is the name
}

// Haptics are logged, one line per output path the action is bound to.
XrResult haptic(XrSession handle, const XrHapticActionInfo* info, const XrHapticVibration* v) {
  Session* s = nullptr;
  if (XrResult r = live_session(handle, s); XR_FAILED(r)) return r;
  if (!info || info->type != XR_TYPE_HAPTIC_ACTION_INFO) return XR_ERROR_VALIDATION_FAILURE;
  Action* action = nullptr;
  if (XrResult r = session_action(*s, info->action, XR_ACTION_TYPE_VIBRATION_OUTPUT,
                                  info->subactionPath, action);
      XR_FAILED(r))
    return r;
  if (s->state != XR_SESSION_STATE_FOCUSED) return XR_SESSION_NOT_FOCUSED;
  const Instance& instance = instance_of(*s);
  const std::string* under = path_name(instance, info->subactionPath);
  const long long frame = s->frame;
  for (const std::string& path : bound_sources(instance, *action, under ? *under : "")) {
    if (v)
      log_line("haptic %lld %s amplitude %g frequency %g duration_ns %lld", frame, path.c_str(),
               static_cast<double>(v->amplitude), static_cast<double>(v->frequency),
               static_cast<long long>(v->duration));
    else
      log_line("haptic_stop %lld %s", frame, path.c_str());
  }
  return XR_SUCCESS;
}

XrResult apply_haptic_feedback(XrSession handle, const XrHapticActionInfo* info,
                               const XrHapticBaseHeader* feedback) {
  if (!feedback || feedback->type != XR_TYPE_HAPTIC_VIBRATION) return XR_ERROR_VALIDATION_FAILURE;
  return haptic(handle, info, reinterpret_cast<const XrHapticVibration*>(feedback));
}

XrResult stop_haptic_feedback(XrSession handle, const XrHapticActionInfo* info) {
  return haptic(handle, info, nullptr);
}

// ---------------------------------------------------------------------------------------------
// Hands (XR_EXT_hand_tracking), replayed from the script's recordings.

XrResult create_hand_tracker(XrSession handle, const XrHandTrackerCreateInfoEXT* info,
                             XrHandTrackerEXT* out) {
  Session* s = nullptr;
  if (XrResult r = live_session(handle, s); XR_FAILED(r)) return r;
  if (!info || !out || info->type != XR_TYPE_HAND_TRACKER_CREATE_INFO_EXT ||
      (info->hand != XR_HAND_LEFT_EXT && info->hand != XR_HAND_RIGHT_EXT) ||
      info->handJointSet != XR_HAND_JOINT_SET_DEFAULT_EXT)
    return XR_ERROR_VALIDATION_FAILURE;
  HandTracker tracker;
  tracker.session = s->id;
  tracker.hand = info->hand == XR_HAND_LEFT_EXT ? left_hand : right_hand;
  *out = handle_of<XrHandTrackerEXT>(add(rt.hand_trackers, tracker).id);
  return XR_SUCCESS;
}

XrResult destroy_hand_tracker(XrHandTrackerEXT handle) {
  HandTracker* tracker = find(rt.hand_trackers, handle);
  if (!tracker) return XR_ERROR_HANDLE_INVALID;
  remove(rt.hand_trackers, tracker->id);
  return XR_SUCCESS;
}

// Logs the hand's tracked state at the first look of each frame, when it changed.
void log_hand(Session& s, Hand hand, bool tracked) {
  if (s.hand_checked_frame[hand] == s.frame) return;
  s.hand_checked_frame[hand] = s.frame;
  if (s.hand_logged[hand] == (tracked ? 1 : 0)) return;
  s.hand_logged[hand] = tracked ? 1 : 0;
  log_line("hand %lld %s %s", static_cast<long long>(s.frame), hand == left_hand ? "left" : "right",
           tracked ? "tracked" : "lost");
}

XrResult locate_hand_joints(XrHandTrackerEXT handle, const XrHandJointsLocateInfoEXT* info,
                            XrHandJointLocationsEXT* locations) {
  HandTracker* tracker = find(rt.hand_trackers, handle);
  if (!tracker) return XR_ERROR_HANDLE_INVALID;
  Session* s = nullptr;
  if (XrResult r = live_session(tracker->session, s); XR_FAILED(r)) return r;
  if (!info || info->type != XR_TYPE_HAND_JOINTS_LOCATE_INFO_EXT || !locations ||
      locations->type != XR_TYPE_HAND_JOINT_LOCATIONS_EXT ||
      locations->jointCount != hand_joint_count || !locations->jointLocations)
    return XR_ERROR_VALIDATION_FAILURE;
  auto* velocities = find_in_out_chain<XrHandJointVelocitiesEXT>(locations->next,
                                                                 XR_TYPE_HAND_JOINT_VELOCITIES_EXT);
  if (velocities && (velocities->jointCount != hand_joint_count || !velocities->jointVelocities))
    return XR_ERROR_VALIDATION_FAILURE;
  const Space* base = find(rt.spaces, info->baseSpace);
  if (!base || base->session != s->id) return XR_ERROR_HANDLE_INVALID;
  if (info->time <= 0) return XR_ERROR_TIME_INVALID;

  const HandFrame* frame = s->first_display_time == 0
                               ? nullptr
                               : script().hand_at(tracker->hand,
                                                  info->time - s->first_display_time);
  const bool tracked = frame && frame->tracked;
  log_hand(*s, tracker->hand, tracked);
  const std::optional<XrPosef> base_pose = pose_in_room(*base);
  locations->isActive = tracked ? XR_TRUE : XR_FALSE;
  for (int j = 0; j < hand_joint_count; ++j) {
    XrHandJointLocationEXT& joint = locations->jointLocations[j];
    joint = {0, identity_pose, 0.0f};
    if (tracked && base_pose && !script().invalid_joints[tracker->hand][j]) {
      joint.locationFlags = XR_SPACE_LOCATION_POSITION_VALID_BIT |
                            XR_SPACE_LOCATION_ORIENTATION_VALID_BIT |
                            XR_SPACE_LOCATION_POSITION_TRACKED_BIT |
                            XR_SPACE_LOCATION_ORIENTATION_TRACKED_BIT;
      joint.pose = compose(inverse(*base_pose), frame->joints[j]);
      joint.radius = frame->radii[j];
    }
    if (velocities) velocities->jointVelocities[j] = {0, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f}};
  }
  return XR_SUCCESS;
}

// ---------------------------------------------------------------------------------------------
// Entry points: each takes the mutex, turns exceptions into results and logs its errors.

template <std::size_t N>
struct Name {
  constexpr Name(const char (&s)[N]) { std::copy_n(s, N, text); }
  char text[N];
};

template <Name name, auto impl>
struct Entry;

template <Name name, class... Args, XrResult (*impl)(Args...)>
struct Entry<name, impl> {
  static XrResult XRAPI_CALL call(Args... args) {
    XrResult result = XR_ERROR_RUNTIME_FAILURE;
    {
      std::lock_guard lock(runtime_mutex);
      try {
        result = impl(args...);
      } catch (const std::bad_alloc&) {
        result = XR_ERROR_OUT_OF_MEMORY;
      } catch (...) {
        result = XR_ERROR_RUNTIME_FAILURE;
      }
      if (XR_FAILED(result)) log_line("error %s %s", name.text, result_string(result).c_str());
    }
    if (pace_until) {
      std::this_thread::sleep_until(*pace_until);
      pace_until.reset();
    }
    return result;
  }
};

struct Proc {
  const char* name;
  PFN_xrVoidFunction function;
  const char* extension;  // that the instance must have enabled, or null
};

// The static_cast checks each implementation against the function's OpenXR prototype.
// clang-format off
#define TSG_PROC(fn, impl, extension) \
  Proc{#fn, reinterpret_cast<PFN_xrVoidFunction>(static_cast<PFN_##fn>(&Entry<#fn, impl>::call)), \
       extension}
// clang-format on

XrResult XRAPI_CALL get_instance_proc_addr(XrInstance handle, const char* name,
                                           PFN_xrVoidFunction* function);

const std::vector<Proc>& procs() {
  static const std::vector<Proc> table{
      {"xrGetInstanceProcAddr", reinterpret_cast<PFN_xrVoidFunction>(&get_instance_proc_addr),
       nullptr},
      TSG_PROC(xrEnumerateInstanceExtensionProperties, enumerate_instance_extension_properties,
               nullptr),
      TSG_PROC(xrEnumerateApiLayerProperties, enumerate_api_layer_properties, nullptr),
      TSG_PROC(xrCreateInstance, create_instance, nullptr),
      TSG_PROC(xrDestroyInstance, destroy_instance, nullptr),
      TSG_PROC(xrGetInstanceProperties, get_instance_properties, nullptr),
      TSG_PROC(xrPollEvent, poll_event, nullptr),
      TSG_PROC(xrResultToString, result_to_string, nullptr),
      TSG_PROC(xrStructureTypeToString, structure_type_to_string, nullptr),
      TSG_PROC(xrStringToPath, string_to_path, nullptr),
      TSG_PROC(xrPathToString, path_to_string, nullptr),
      TSG_PROC(xrGetSystem, get_system, nullptr),
      TSG_PROC(xrGetSystemProperties, get_system_properties, nullptr),
      TSG_PROC(xrEnumerateViewConfigurations, enumerate_view_configurations, nullptr),
      TSG_PROC(xrGetViewConfigurationProperties, get_view_configuration_properties, nullptr),
      TSG_PROC(xrEnumerateViewConfigurationViews, enumerate_view_configuration_views, nullptr),
      TSG_PROC(xrEnumerateEnvironmentBlendModes, enumerate_environment_blend_modes, nullptr),
      TSG_PROC(xrGetOpenGLGraphicsRequirementsKHR, get_opengl_graphics_requirements,
               XR_KHR_OPENGL_ENABLE_EXTENSION_NAME),
      TSG_PROC(xrCreateSession, create_session, nullptr),
      TSG_PROC(xrDestroySession, destroy_session, nullptr),
      TSG_PROC(xrBeginSession, begin_session, nullptr),
      TSG_PROC(xrEndSession, end_session, nullptr),
      TSG_PROC(xrRequestExitSession, request_exit_session, nullptr),
      TSG_PROC(xrEnumerateReferenceSpaces, enumerate_reference_spaces, nullptr),
      TSG_PROC(xrCreateReferenceSpace, create_reference_space, nullptr),
      TSG_PROC(xrGetReferenceSpaceBoundsRect, get_reference_space_bounds_rect, nullptr),
      TSG_PROC(xrCreateActionSpace, create_action_space, nullptr),
      TSG_PROC(xrLocateSpace, locate_space, nullptr),
      TSG_PROC(xrDestroySpace, destroy_space, nullptr),
      TSG_PROC(xrLocateViews, locate_views, nullptr),
      TSG_PROC(xrEnumerateSwapchainFormats, enumerate_swapchain_formats, nullptr),
      TSG_PROC(xrCreateSwapchain, create_swapchain, nullptr),
      TSG_PROC(xrDestroySwapchain, destroy_swapchain, nullptr),
      TSG_PROC(xrEnumerateSwapchainImages, enumerate_swapchain_images, nullptr),
      TSG_PROC(xrAcquireSwapchainImage, acquire_swapchain_image, nullptr),
      TSG_PROC(xrWaitSwapchainImage, wait_swapchain_image, nullptr),
      TSG_PROC(xrReleaseSwapchainImage, release_swapchain_image, nullptr),
      TSG_PROC(xrWaitFrame, wait_frame, nullptr),
      TSG_PROC(xrBeginFrame, begin_frame, nullptr),
      TSG_PROC(xrEndFrame, end_frame, nullptr),
      TSG_PROC(xrCreateActionSet, create_action_set, nullptr),
      TSG_PROC(xrDestroyActionSet, destroy_action_set, nullptr),
      TSG_PROC(xrCreateAction, create_action, nullptr),
      TSG_PROC(xrDestroyAction, destroy_action, nullptr),
      TSG_PROC(xrSuggestInteractionProfileBindings, suggest_interaction_profile_bindings, nullptr),
      TSG_PROC(xrAttachSessionActionSets, attach_session_action_sets, nullptr),
      TSG_PROC(xrGetCurrentInteractionProfile, get_current_interaction_profile, nullptr),
      TSG_PROC(xrSyncActions, sync_actions, nullptr),
      TSG_PROC(xrGetActionStateBoolean, get_action_state_boolean, nullptr),
      TSG_PROC(xrGetActionStateFloat, get_action_state_float, nullptr),
      TSG_PROC(xrGetActionStatePose, get_action_state_pose, nullptr),
      TSG_PROC(xrEnumerateBoundSourcesForAction, enumerate_bound_sources_for_action, nullptr),
      TSG_PROC(xrGetInputSourceLocalizedName, get_input_source_localized_name, nullptr),
      TSG_PROC(xrApplyHapticFeedback, apply_haptic_feedback, nullptr),
      TSG_PROC(xrStopHapticFeedback, stop_haptic_feedback, nullptr),
      TSG_PROC(xrCreateHandTrackerEXT, create_hand_tracker, XR_EXT_HAND_TRACKING_EXTENSION_NAME),
      TSG_PROC(xrDestroyHandTrackerEXT, destroy_hand_tracker, XR_EXT_HAND_TRACKING_EXTENSION_NAME),
      TSG_PROC(xrLocateHandJointsEXT, locate_hand_joints, XR_EXT_HAND_TRACKING_EXTENSION_NAME),
  };
  return table;
}

#undef TSG_PROC

// Not logged on failure: the loader asks for every function it knows when it makes an instance.
XrResult XRAPI_CALL get_instance_proc_addr(XrInstance handle, const char* name,
                                           PFN_xrVoidFunction* function) {
  if (!name || !function) return XR_ERROR_VALIDATION_FAILURE;
  *function = nullptr;
  std::lock_guard lock(runtime_mutex);
  const std::vector<Proc>& table = procs();
  auto proc = std::find_if(table.begin(), table.end(),
                           [&](const Proc& p) { return std::strcmp(p.name, name) == 0; });
  if (handle == XR_NULL_HANDLE) {  // only what comes before an instance
    const bool before_instance = std::strcmp(name, "xrEnumerateInstanceExtensionProperties") == 0 ||
                                 std::strcmp(name, "xrEnumerateApiLayerProperties") == 0 ||
                                 std::strcmp(name, "xrCreateInstance") == 0;
    if (!before_instance)
      return proc == table.end() ? XR_ERROR_FUNCTION_UNSUPPORTED : XR_ERROR_HANDLE_INVALID;
  } else {
    const Instance* instance = find(rt.instances, handle);
    if (!instance) return XR_ERROR_HANDLE_INVALID;
    if (proc == table.end() || (proc->extension && !instance->enabled(proc->extension)))
      return XR_ERROR_FUNCTION_UNSUPPORTED;
  }
  *function = proc->function;
  return XR_SUCCESS;
}

}  // namespace
}  // namespace tsg::xr_runtime

// The one exported symbol: the loader calls it right after loading the module.
extern "C" __attribute__((visibility("default"))) XrResult XRAPI_CALL
xrNegotiateLoaderRuntimeInterface(const XrNegotiateLoaderInfo* loader,
                                  XrNegotiateRuntimeRequest* request) {
  if (!loader || loader->structType != XR_LOADER_INTERFACE_STRUCT_LOADER_INFO ||
      loader->structVersion != XR_LOADER_INFO_STRUCT_VERSION ||
      loader->structSize != sizeof(XrNegotiateLoaderInfo) || !request ||
      request->structType != XR_LOADER_INTERFACE_STRUCT_RUNTIME_REQUEST ||
      request->structVersion != XR_RUNTIME_INFO_STRUCT_VERSION ||
      request->structSize != sizeof(XrNegotiateRuntimeRequest))
    return XR_ERROR_INITIALIZATION_FAILED;
  if (loader->minInterfaceVersion > XR_CURRENT_LOADER_RUNTIME_VERSION ||
      loader->maxInterfaceVersion < XR_CURRENT_LOADER_RUNTIME_VERSION ||
      loader->minApiVersion > XR_CURRENT_API_VERSION ||
      XR_VERSION_MAJOR(loader->maxApiVersion) < XR_VERSION_MAJOR(XR_CURRENT_API_VERSION))
    return XR_ERROR_INITIALIZATION_FAILED;
  request->runtimeInterfaceVersion = XR_CURRENT_LOADER_RUNTIME_VERSION;
  request->runtimeApiVersion = XR_CURRENT_API_VERSION;
  request->getInstanceProcAddr = tsg::xr_runtime::get_instance_proc_addr;
  return XR_SUCCESS;
}
