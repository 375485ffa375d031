#include "view/panel.h"

#include <imgui.h>

#include <algorithm>
#include <cfloat>
#include <cstdio>
#include <exception>
#include <type_traits>

#include "measure/linear.h"
#include "view/annotations.h"
#include "view/renderer.h"

namespace tsg {

void Panel::draw(ViewSession& session) {
  // Along the right edge, clear of the overlay and the scale bar, as high as the window: what
  // does not fit scrolls, and text wraps at the panel's edge.
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  const float margin = 10;
  ImGui::SetNextWindowPos(ImVec2(display.x - margin, margin), ImGuiCond_Always, ImVec2(1, 0));
  ImGui::SetNextWindowSize(ImVec2(std::max(200.0f, std::min(panel_width, display.x - 2 * margin)),
                                  std::max(120.0f, display.y - 2 * margin)),
                           ImGuiCond_Always);
  ImGui::Begin("Tensegrity", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize);
  ImGui::PushTextWrapPos(0);  // every Text wraps at the panel's edge
  // Labels right of their widgets: room for the longest (an environment key).
  ImGui::PushItemWidth(-(ImGui::CalcTextSize("exclude_bonded_contacts").x +
                         ImGui::GetStyle().ItemInnerSpacing.x + 2));
  ImGui::Text("cycle %llu", (unsigned long long)session.cycle());
  ImGui::Checkbox("pause (space)", &session.paused);
  ImGui::SameLine();
  if (ImGui::Button("step (s)")) session.step();
  ImGui::SameLine();
  if (ImGui::Button("reset (x)")) reset(session);
  int cycles = int(session.settings().cycles_per_frame);
  if (ImGui::SliderInt("cycles/frame", &cycles, 1, 1000, "%d", ImGuiSliderFlags_Logarithmic))
    session.settings().cycles_per_frame = std::uint64_t(cycles);
  warnings(session);  // at the top, where they are seen

  if (ImGui::CollapsingHeader("Environment", ImGuiTreeNodeFlags_DefaultOpen)) environment(session);
  if (ImGui::CollapsingHeader("Object", ImGuiTreeNodeFlags_DefaultOpen)) object(session);
  if (session.hands_frame() && ImGui::CollapsingHeader("Hands", ImGuiTreeNodeFlags_DefaultOpen))
    hands(session);

  if (ImGui::CollapsingHeader("View", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::Checkbox("anchors and springs (a)", &session.structure);
    int colour = int(session.colour);
    const char* names[] = {to_string(ColourBy::object), to_string(ColourBy::strain),
                           to_string(ColourBy::speed), to_string(ColourBy::b_factor)};
    if (ImGui::Combo("colour by (c)", &colour, names, 4)) session.colour = ColourBy(colour);
    if (ImGui::Button("reset view (r)")) session.reset_view();
    double k = session.settings().trap_stiffness;
    const double lo = 1e-4, hi = 1;
    if (ImGui::SliderScalar("grab stiffness", ImGuiDataType_Double, &k, &lo, &hi, "%.4g",
                            ImGuiSliderFlags_Logarithmic))
      session.settings().trap_stiffness = k;
  }
  if (ImGui::CollapsingHeader("Output", ImGuiTreeNodeFlags_DefaultOpen)) {
    if (session.recording()) {
      if (ImGui::Button("stop recording (t)")) session.stop_recording();
    } else if (ImGui::Button("record trajectory (t)")) {
      message = "recording to " + session.start_recording();
    }
    ImGui::SameLine();
    if (ImGui::Button("screenshot (p)")) screenshot_requested = true;
  }
  layout_ = {ImGui::GetWindowPos().x,  ImGui::GetWindowPos().y, ImGui::GetWindowSize().x,
             ImGui::GetWindowSize().y, ImGui::GetScrollMaxX(),  ImGui::GetScrollMaxY()};
  ImGui::PopItemWidth();
  ImGui::PopTextWrapPos();
  ImGui::End();
}

void Panel::reset(ViewSession& session) {
  session.reset_simulation();
  pending_.reset();
  message.clear();
}

// What needs a decision or went wrong, in plain words, each with what to do about it: a failed
// run (reset), a held change that would break the simulation (cancel or apply), an object past
// the limit (reset), and the last error or output file.
void Panel::warnings(ViewSession& session) {
  const ImVec4 red(1, 0.45f, 0.35f, 1), amber(1, 0.8f, 0.25f, 1);
  const auto& objects = session.scene().objects;
  if (!session.failure.empty()) {
    ImGui::Separator();
    ImGui::TextColored(red,
                       "The simulation broke down: %s. It is paused at the last good state; "
                       "reset it to start again from the scene's beginning.",
                       session.failure.c_str());
    if (ImGui::Button("reset the simulation (x)")) reset(session);
  } else if (pending_) {
    const Environment& env = session.simulation().environment();
    ImGui::Separator();
    ImGui::TextColored(amber,
                       "%s = %.4g for %s would break the simulation: its stiffest mode %.3g "
                       "is past the stability limit %.3g of the update at drag %.3g, so the "
                       "positions grow without bound and become NaN within a few cycles.",
                       pending_->parameter->name, pending_->value,
                       objects[pending_->object].name.c_str(), pending_->prediction.stiffest_mode,
                       stability_limit(env.drag), env.drag);
    if (ImGui::Button("cancel (keep it stable)")) pending_.reset();
    ImGui::SameLine();
    if (pending_ && ImGui::Button("apply anyway")) {
      apply(session, pending_->object, *pending_->parameter, pending_->value);
      pending_.reset();
    }
  } else {
    // The selected object (the Object section's, whose prediction is solved anyway: solving
    // every filament of a swarm would stall the first frame).
    const std::size_t k = session.selected.value_or(0);
    if (k < objects.size() && objects[k].type == "tensegrity" &&
        !is_stable(prediction(session, k), session.simulation().environment())) {
      ImGui::Separator();
      ImGui::TextColored(red,
                         "%s #%u is past the stability limit: the simulation will break down "
                         "(NaN) within a few cycles.",
                         objects[k].name.c_str(), objects[k].nodes.id);
      if (ImGui::Button("reset the simulation (x)")) reset(session);
    }
  }
  if (!message.empty()) ImGui::TextWrapped("%s", message.c_str());
}

// Each hand's tracking and grip, and each haptic site's feedback as three bars (vibration
// frequency, vibration amplitude, pressure; 0-255 as sent to the glove).
void Panel::hands(ViewSession& session) {
  if (session.has_mouse_hand())
    ImGui::Checkbox("hand mode: the mouse moves the hand (h)", &session.hand_mode);
  const HandsFrame& f = *session.hands_frame();
  for (std::size_t h = 0; h < std::min<std::size_t>(2, f.hands.size()); ++h) {
    if (!f.hands[h]) continue;
    const HandFrame& hand = *f.hands[h];
    ImGui::Text("%s hand: %s, %s%s", to_string(Hand(h)),
                hand.tracked ? "tracked" : "tracking lost (frozen)", to_string(hand.gesture),
                hand.held ? (", holding " + std::to_string(hand.held)).c_str() : "");
    if (!ImGui::BeginTable(to_string(Hand(h)), 4, ImGuiTableFlags_SizingStretchProp)) continue;
    ImGui::TableSetupColumn("site", ImGuiTableColumnFlags_WidthFixed,
                            ImGui::CalcTextSize("middle").x);  // the longest site's name
    for (const char* name : {"frequency", "amplitude", "pressure"})
      ImGui::TableSetupColumn(name, ImGuiTableColumnFlags_WidthStretch);
    ImGui::TableHeadersRow();
    for (std::size_t s = 0; s < haptic_site_count; ++s) {
      const HapticCommand& c = hand.sites[s].command;
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(to_string(HapticSite(s)));
      for (const std::uint8_t v : {c.frequency, c.amplitude, c.pressure}) {
        ImGui::TableNextColumn();
        ImGui::ProgressBar(float(v) / 255.0f, ImVec2(-FLT_MIN, 0), std::to_string(v).c_str());
      }
    }
    ImGui::EndTable();
  }
  ImGui::TextDisabled("as sent to the glove, 0-255");
  const std::size_t n = session.hand_events.size();
  for (std::size_t i = n > 3 ? n - 3 : 0; i < n; ++i)
    ImGui::TextWrapped("%s", session.hand_events[i].c_str());
}

TSG_MEMBER_ACCESS_BEGIN
// One field of a parameter table as a control: bounded numbers as sliders over their range,
// others typed in (Enter applies), switches as check boxes, with the unit and doc as tooltip.
template <class S>
bool edit_field(const Field<S>& f, S& s) {
  const bool changed = with_member(f, s, [&](auto& v) {
    using T = std::decay_t<decltype(v)>;
    if constexpr (std::is_same_v<T, double>) {
      if (f.range.min > -HUGE_VAL && f.range.max < HUGE_VAL) {
        const double lo = f.range.min, hi = f.range.max_open ? 0.99 * f.range.max : f.range.max;
        return ImGui::SliderScalar(f.key, ImGuiDataType_Double, &v, &lo, &hi, "%.3g");
      }
      return ImGui::InputDouble(f.key, &v, 0, 0, "%.4g", ImGuiInputTextFlags_EnterReturnsTrue);
    } else if constexpr (std::is_same_v<T, Vec3d>) {
      double c[3] = {v.x, v.y, v.z};
      if (!ImGui::InputScalarN(f.key, ImGuiDataType_Double, c, 3, nullptr, nullptr, "%.3g",
                               ImGuiInputTextFlags_EnterReturnsTrue))
        return false;
      v = {c[0], c[1], c[2]};
      return true;
    } else if constexpr (std::is_same_v<T, bool>) {
      return ImGui::Checkbox(f.key, &v);
    } else if constexpr (std::is_same_v<T, std::uint64_t>) {
      return ImGui::InputScalar(f.key, ImGuiDataType_U64, &v, nullptr, nullptr, nullptr,
                                ImGuiInputTextFlags_EnterReturnsTrue);
    } else {
      return false;
    }
  });
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s%s%s", f.doc, *f.unit ? "; " : "", f.unit);
  return changed;
}
TSG_MEMBER_ACCESS_END

// Every field of the environment's table: any may change between two cycles.
void Panel::environment(ViewSession& session) {
  Environment env = session.simulation().environment();
  bool changed = false;
  for (const Field<Environment>& f : parameters<Environment>().fields)
    changed |= edit_field(f, env);
  if (!changed) return;
  try {
    session.simulation().set_environment(env);
  } catch (const std::exception& e) {
    message = e.what();
  }
}

// The prediction for the object's current parameters, solved again only when they changed (by
// the panel or a reset).
const ObjectPrediction& Panel::prediction(const ViewSession& session, std::size_t object) {
  const TensegrityParams& now = session.params[object];
  auto it = predictions_.find(object);
  bool current = it != predictions_.end();
  for (const ObjectParameter& p : live_parameters())
    current = current && it->second.params.*p.field == now.*p.field;
  if (!current)
    it = predictions_.insert_or_assign(object, Cached{now, predict(now, session.scene().units)})
             .first;
  return it->second.prediction;
}

// The selected object, or with `all_copies_` every object of its name (a swarm's filaments).
void Panel::apply(ViewSession& session, std::size_t object, const ObjectParameter& parameter,
                  double value) {
  const auto& objects = session.scene().objects;
  try {
    std::vector<std::uint32_t> ids;
    std::vector<std::size_t> changed;
    for (std::size_t k = 0; k < objects.size(); ++k) {
      if (k != object && !(all_copies_ && objects[k].name == objects[object].name)) continue;
      ids.push_back(objects[k].nodes.id);
      changed.push_back(k);
    }
    set_object_parameter(session.simulation(), ids, parameter, value);
    for (std::size_t k : changed) session.params[k].*parameter.field = value;
  } catch (const std::exception& e) {
    message = e.what();
  }
}

void Panel::object(ViewSession& session) {
  const auto& objects = session.scene().objects;
  if (objects.empty()) return;
  std::size_t k = session.selected.value_or(0);
  char label[96];
  std::snprintf(label, sizeof label, "%s #%u", objects[k].name.c_str(), objects[k].nodes.id);
  if (ImGui::BeginCombo("object", label)) {
    for (std::size_t i = 0; i < objects.size(); ++i) {
      std::snprintf(label, sizeof label, "%s #%u", objects[i].name.c_str(), objects[i].nodes.id);
      if (ImGui::Selectable(label, i == k)) k = i;
    }
    ImGui::EndCombo();
  }
  session.selected = k;
  if (objects[k].type != "tensegrity") {
    ImGui::TextWrapped("A %s object: no live parameters.", objects[k].type.c_str());
    return;
  }
  ImGui::Checkbox(("every " + objects[k].name).c_str(), &all_copies_);
  const Environment& env = session.simulation().environment();
  const double drag = env.drag;
  for (const ObjectParameter& parameter : live_parameters()) {
    double value = session.params[k].*parameter.field;
    if (!ImGui::InputDouble(parameter.name, &value, 0, 0, "%.5g",
                            ImGuiInputTextFlags_EnterReturnsTrue))
      continue;
    TensegrityParams proposed = session.params[k];
    proposed.*parameter.field = value;
    const ObjectPrediction next = predict(proposed, session.scene().units);
    if (is_stable(prediction(session, k), env) && !is_stable(next, env))
      pending_ = Pending{k, &parameter, value, next};
    else
      apply(session, k, parameter, value);
  }
  const ObjectPrediction& now = prediction(session, k);
  ImGui::Text("EI = %.3g N m^2 (%.4g sim.)", now.ei_si, now.ei_sim);
  if (env.overdamped())
    ImGui::Text("stiffest mode %.3g (overdamped: no stability limit)", now.stiffest_mode);
  else
    ImGui::Text("stiffest mode %.3g, limit %.3g", now.stiffest_mode, stability_limit(drag));
}

void Panel::draw_overlay(ViewSession& session, double frame_seconds, int width, int height) {
  const System& system = session.scene().system;
  ImGui::SetNextWindowPos(ImVec2(10, 10));
  ImGui::Begin("overlay", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                   ImGuiWindowFlags_NoInputs | ImGuiWindowFlags_NoSavedSettings);
  ImGui::Text("frame %.1f ms (%.0f /s)", 1e3 * frame_seconds,
              frame_seconds > 0 ? 1 / frame_seconds : 0.0);
  ImGui::Text("%.3g cycles/s, %llu per frame%s", session.cycles_per_second(),
              (unsigned long long)session.settings().cycles_per_frame,
              session.paused ? " (paused)" : "");
  ImGui::Text("%zu nodes (%zu particles), %zu springs", system.nodes.size(),
              system.particle_count(), system.springs.size());
  if (session.scene().physical_time())
    ImGui::Text("t = %.3g s", session.scene().time_s(session.cycle()));
  ImGui::End();

  // The scale bar, the colour mode's legend (left of the panel) and the clamps and loads.
  ImDrawList& d = *ImGui::GetBackgroundDrawList();
  const OverlayStyle style = overlay_style(background_colour);
  draw_scale_bar(d, session, width, height, style);
  const float e = ImGui::GetFontSize();
  draw_legend(d, legend(session.scene(), session.state(), session.colour),
              layout_.width > 0 ? layout_.x - e : float(width) - e, float(height) - 1.5f * e,
              style);
  draw_mechanics(d, session, width, height, style);  // on top
}

}  // namespace tsg
