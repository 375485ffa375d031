#include "xr/controls.h"

#include <algorithm>

namespace tsg {

const VrControlInfo& info(VrControl control) {
  static const VrControlInfo table[] = {
      {"aim", "Aim (pointer hand)", VrControlKind::pose},
      {"grip", "Grip (scene manipulation)", VrControlKind::pose},
      {"grab", "Grab (trigger)", VrControlKind::scalar},
      {"squeeze", "Move the scene (squeeze)", VrControlKind::scalar},
      {"menu", "Recentre", VrControlKind::boolean},
      {"vibrate", "Touch feedback", VrControlKind::vibration},
  };
  return table[std::size_t(control)];
}

namespace {

// The bindings a profile has on both hands: `input` names inputs relative to /user/hand/X/.
VrProfileBindings profile(const std::string& name,
                          const std::vector<std::pair<VrControl, std::string>>& both,
                          const std::vector<std::pair<VrControl, std::string>>& left_only = {}) {
  VrProfileBindings p{"/interaction_profiles/" + name, {}};
  for (const char* hand : {"left", "right"})
    for (const auto& [control, input] : both)
      p.bindings.push_back({control, std::string("/user/hand/") + hand + "/" + input});
  for (const auto& [control, input] : left_only)
    p.bindings.push_back({control, "/user/hand/left/" + input});
  return p;
}

}  // namespace

const std::vector<VrProfileBindings>& suggested_bindings() {
  using C = VrControl;
  static const std::vector<VrProfileBindings> table{
      profile("khr/simple_controller", {{C::aim, "input/aim/pose"},
                                        {C::grip, "input/grip/pose"},
                                        {C::grab, "input/select/click"},
                                        {C::menu, "input/menu/click"},
                                        {C::vibrate, "output/haptic"}}),
      profile("oculus/touch_controller",
              {{C::aim, "input/aim/pose"},
               {C::grip, "input/grip/pose"},
               {C::grab, "input/trigger/value"},
               {C::squeeze, "input/squeeze/value"},
               {C::vibrate, "output/haptic"}},
              {{C::menu, "input/menu/click"}}),
      profile("valve/index_controller", {{C::aim, "input/aim/pose"},
                                         {C::grip, "input/grip/pose"},
                                         {C::grab, "input/trigger/value"},
                                         {C::squeeze, "input/squeeze/value"},
                                         {C::menu, "input/b/click"},
                                         {C::vibrate, "output/haptic"}}),
      profile("htc/vive_controller", {{C::aim, "input/aim/pose"},
                                      {C::grip, "input/grip/pose"},
                                      {C::grab, "input/trigger/value"},
                                      {C::squeeze, "input/squeeze/click"},
                                      {C::menu, "input/menu/click"},
                                      {C::vibrate, "output/haptic"}}),
  };
  return table;
}

Vibration vibration(const std::array<HapticSiteFrame, haptic_site_count>& sites) {
  Vibration v;
  int strongest = 0, frequency = 0;
  for (const HapticSiteFrame& s : sites) {
    const int level = std::max(s.command.pressure, s.command.amplitude);
    if (level > strongest) strongest = level, frequency = s.command.frequency;
  }
  v.amplitude = float(strongest) / 255.0f;
  if (strongest > 0 && frequency > 0) v.frequency_hz = 60.0f + 260.0f * float(frequency) / 255.0f;
  return v;
}

}  // namespace tsg
