#include "scene/key_docs.h"

#include <cstdio>

#include "core/environment.h"
#include "interact/grab.h"
#include "interact/haptic_rendering.h"
#include "interact/particle_hand.h"
#include "scene/object_types.h"
#include "scene/scene_spec.h"

namespace tsg {
namespace {

std::string section(const std::string& title, const std::string& rows) {
  return "### " + title +
         "\n\n| key | unit | valid | default | meaning |\n|---|---|---|---|---|\n" + rows + "\n";
}

std::string part_ids(const std::array<std::uint8_t, haptic_site_count>& parts) {
  std::string out(1, '[');
  for (std::uint8_t id : parts) {
    char hex[8];
    std::snprintf(hex, sizeof hex, "%s0x%02X", out.size() > 1 ? ", " : "", unsigned(id));
    out += hex;
  }
  return out.append("]");
}

}  // namespace

std::string scene_key_tables() {
  const HandsSetup defaults;
  std::string out;
  out += section("[units]", key_rows<UnitsPreset, Units>());
  out += section("[environment]", key_rows<Environment>());
  out += section("[run]", key_rows<Scene>());
  out += section("[output]", key_rows<SceneOutput>());
  out += section("[[object]]: every type", key_rows<ObjectCommon, PlacementSpec>());
  for (const ObjectType& type : object_types())
    out += section("[[object]] type = \"" + type.name + "\": " + type.doc, type.key_docs());
  out += section("[object.load]", key_rows<LoadSpec>());
  out += section("[[object.shape]]", key_rows<ShapeSpec>());
  out += section("[[joint]]", key_rows<JointSpec>());
  out += section("[[trap]]", key_rows<TrapSpec>());
  out += section("[[trigger]]", key_rows<TriggerSpec>());
  out += section("[hands]", key_rows<HandConfig, HandsSetup>());
  out += section("[hands.grab]", key_rows<GrabConfig>());
  out += section("[haptics]",
                 key_rows<HapticMapping>() + "| `parts_left` |  | 6 part IDs, 0 to 255 | `" +
                     part_ids(defaults.parts_left) +
                     "` | glove part of each left-hand site (thumb, index, middle, ring, little, "
                     "wrist) |\n| `parts_right` |  | 6 part IDs, 0 to 255 | `" +
                     part_ids(defaults.parts_right) + "` | the same for the right hand |\n");
  return out;
}

}  // namespace tsg
