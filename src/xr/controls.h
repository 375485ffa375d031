// The controllers (docs/vr.md): one action set, suggested bindings for the common interaction
// profiles, and the haptic frame's commands as a controller's vibration. Plain data and
// functions, so that the tests check them without a runtime.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "interact/hand_haptics.h"

namespace tsg {

// The actions, each on both hands (subaction paths /user/hand/left and /user/hand/right).
enum class VrControl { aim, grip, grab, squeeze, menu, vibrate };
inline constexpr std::array<VrControl, 6> vr_controls{VrControl::aim,  VrControl::grip,
                                                      VrControl::grab, VrControl::squeeze,
                                                      VrControl::menu, VrControl::vibrate};
enum class VrControlKind { pose, boolean, scalar, vibration };
struct VrControlInfo {
  const char* name;  // the action's name (lower case, as OpenXR wants)
  const char* localized;
  VrControlKind kind;
};
const VrControlInfo& info(VrControl control);

struct VrBinding {
  VrControl control;
  std::string path;  // e.g. /user/hand/right/input/trigger/value
};
struct VrProfileBindings {
  std::string profile;  // e.g. /interaction_profiles/oculus/touch_controller
  std::vector<VrBinding> bindings;
};
// khr/simple_controller, oculus/touch_controller, valve/index_controller, htc/vive_controller:
// aim and grip poses, grab on the trigger (select on the simple controller), squeeze on the
// grip button (none on the simple controller), menu (recentre) where the controller has one.
const std::vector<VrProfileBindings>& suggested_bindings();

// A controller's vibration for one haptic frame of its hand (the glove's commands, one per
// site): the strongest site's pressure or amplitude level, whichever is larger, as the
// amplitude (0..1), and its frequency level as 60..320 Hz (0: the runtime's default).
struct Vibration {
  float amplitude = 0;
  float frequency_hz = 0;  // 0: XR_FREQUENCY_UNSPECIFIED
};
Vibration vibration(const std::array<HapticSiteFrame, haptic_site_count>& sites);

}  // namespace tsg
