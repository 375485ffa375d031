#include "view/annotations.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "view/scale_bar.h"
#include "view/view_session.h"

namespace tsg {
namespace {

ImU32 colour(const Rgb& c, float alpha = 1) {
  return IM_COL32(int(255 * c[0] + 0.5f), int(255 * c[1] + 0.5f), int(255 * c[2] + 0.5f),
                  int(255 * alpha + 0.5f));
}

float em() { return ImGui::GetFontSize(); }

// Whether the scene's units give lengths and forces in SI (not the bare simulation preset).
bool physical(const Units& u) { return !(u.name == "simulation" && u.diameter_m == 1); }

ImVec2 operator+(ImVec2 a, ImVec2 b) { return {a.x + b.x, a.y + b.y}; }
ImVec2 operator-(ImVec2 a, ImVec2 b) { return {a.x - b.x, a.y - b.y}; }
ImVec2 operator*(ImVec2 a, float s) { return {a.x * s, a.y * s}; }
float length(ImVec2 a) { return std::sqrt(a.x * a.x + a.y * a.y); }

std::optional<ImVec2> on_screen(const ViewSession& s, Vec3d p, int width, int height) {
  const auto q = project(s.camera, p, width, height);
  if (!q) return std::nullopt;
  return ImVec2(float(q->at(0)), float(q->at(1)));
}

// The screen length of a scene length at point p (across the view).
float pixels(const ViewSession& s, Vec3d p, double scene_length, int width, int height) {
  const auto a = on_screen(s, p, width, height),
             b = on_screen(s, p + s.camera.up() * scene_length, width, height);
  return a && b ? length(*b - *a) : 0;
}

void text_at(ImDrawList& d, ImVec2 p, const OverlayStyle& style, const std::string& text) {
  d.AddText(p, colour(style.text), text.c_str());
}

ImVec2 text_size(const std::string& text) { return ImGui::CalcTextSize(text.c_str()); }

Vec3d centroid(const std::vector<Vec3d>& points) {
  Vec3d c{};
  for (const Vec3d& p : points) c += p;
  return points.empty() ? c : c * (1.0 / double(points.size()));
}

void dashed(ImDrawList& d, ImVec2 a, ImVec2 b, ImU32 c, float thickness, float dash) {
  const float l = length(b - a);
  if (l < 1) return;
  const ImVec2 u = (b - a) * (1 / l);
  for (float t = 0; t < l; t += 2 * dash)
    d.AddLine(a + u * t, a + u * std::min(t + dash, l), c, thickness);
}

}  // namespace

OverlayStyle overlay_style(const Rgb& background) {
  OverlayStyle s;
  const float luminance = 0.2126f * background[0] + 0.7152f * background[1] +
                          0.0722f * background[2];
  if (luminance > 0.5f) {
    s.text = {0, 0, 0};
    s.box = {1, 1, 1};
    s.box_alpha = 0.6f;
    s.clamp = {0.27f, 0.29f, 0.33f};
    s.load = {0.86f, 0.39f, 0.0f};
  }
  return s;
}

void draw_caption(ImDrawList& d, const ViewSession& s, const OverlayStyle& style) {
  std::string text = "cycle " + std::to_string(s.cycle());
  if (s.scene().physical_time())
    text.append("   t = ").append(si_quantity(s.scene().time_s(s.cycle()), "s"));
  const float e = em();
  const ImVec2 size = text_size(text);
  d.AddRectFilled(ImVec2(e, e), ImVec2(2 * e + size.x, 1.6f * e + size.y),
                  colour(style.box, style.box_alpha), 0.3f * e);
  text_at(d, ImVec2(1.5f * e, 1.3f * e), style, text);
}

void draw_scale_bar(ImDrawList& d, const ViewSession& s, int width, int height,
                    const OverlayStyle& style) {
  const Units& units = s.scene().units;
  const double metres_per_pixel = units.length_m(s.camera.pixel_size(height));
  ScaleBar bar = scale_bar(metres_per_pixel, 0.25 * width);
  if (!physical(units)) {  // lengths in diameters
    char label[48];
    std::snprintf(label, sizeof label, "%g diameter%s", bar.metres, bar.metres == 1 ? "" : "s");
    bar.label = label;
  }
  const float e = em(), x0 = 1.5f * e, y0 = float(height) - 1.5f * e;
  const ImVec2 label = text_size(bar.label);
  d.AddRectFilled(ImVec2(x0 - 0.5f * e, y0 - label.y - 0.9f * e),
                  ImVec2(x0 + std::max(float(bar.pixels), label.x) + 0.5f * e, y0 + 0.6f * e),
                  colour(style.box, style.box_alpha), 0.3f * e);
  d.AddLine(ImVec2(x0, y0), ImVec2(x0 + float(bar.pixels), y0), colour(style.text),
            std::max(2.0f, 0.25f * e));
  for (float x : {x0, x0 + float(bar.pixels)})
    d.AddLine(ImVec2(x, y0 - 0.3f * e), ImVec2(x, y0 + 0.3f * e), colour(style.text),
              std::max(1.0f, 0.15f * e));
  text_at(d, ImVec2(x0, y0 - label.y - 0.4f * e), style, bar.label);
}

void draw_legend(ImDrawList& d, const Legend& l, float right, float bottom,
                 const OverlayStyle& style) {
  const float e = em();
  std::vector<std::string> rows;  // swatches' names
  for (const auto& [rgb, name] : l.swatches) rows.push_back(name);
  if (l.more) rows.push_back(std::string("and ").append(std::to_string(l.more)).append(" more"));
  // The bar is wide enough for its three labels side by side.
  const float bar_w = std::max(12 * e, text_size(l.ramp_labels[0]).x +
                                           text_size(l.ramp_labels[1]).x +
                                           text_size(l.ramp_labels[2]).x + 3 * e),
              bar_h = 0.9f * e, line = 1.25f * e;
  float w = text_size(l.title).x;
  for (const std::string& r : rows) w = std::max(w, 1.4f * e + text_size(r).x);
  if (!l.ramp.empty()) w = std::max(w, bar_w);
  const float h = line + (l.ramp.empty() ? line * float(rows.size()) : bar_h + 0.3f * e + line);
  const float x0 = right - w, y0 = bottom - h;
  d.AddRectFilled(ImVec2(x0 - 0.5f * e, y0 - 0.5f * e),
                  ImVec2(x0 + w + 0.5f * e, y0 + h + 0.3f * e), colour(style.box, style.box_alpha),
                  0.3f * e);
  text_at(d, ImVec2(x0, y0), style, l.title);
  float y = y0 + line;
  if (!l.ramp.empty()) {
    const float step = bar_w / float(l.ramp.size() - 1);
    for (std::size_t i = 0; i + 1 < l.ramp.size(); ++i)
      d.AddRectFilledMultiColor(ImVec2(x0 + step * float(i), y),
                                ImVec2(x0 + step * float(i + 1), y + bar_h), colour(l.ramp[i]),
                                colour(l.ramp[i + 1]), colour(l.ramp[i + 1]), colour(l.ramp[i]));
    const float ly = y + bar_h + 0.3f * e;
    text_at(d, ImVec2(x0, ly), style, l.ramp_labels[0]);
    text_at(d, ImVec2(x0 + 0.5f * (bar_w - text_size(l.ramp_labels[1]).x), ly), style,
            l.ramp_labels[1]);
    text_at(d, ImVec2(x0 + bar_w - text_size(l.ramp_labels[2]).x, ly), style, l.ramp_labels[2]);
    return;
  }
  for (std::size_t i = 0; i < rows.size(); ++i, y += line) {
    if (i < l.swatches.size())
      d.AddRectFilled(ImVec2(x0, y + 0.1f * e), ImVec2(x0 + 0.9f * e, y + e),
                      colour(l.swatches[i].first));
    text_at(d, ImVec2(x0 + 1.4f * e, y), style, rows[i]);
  }
}

void draw_mechanics(ImDrawList& d, const ViewSession& s, int width, int height,
                    const OverlayStyle& style) {
  const Scene& scene = s.scene();
  const Nodes& nodes = scene.system.nodes;
  const NodeState& state = s.state();
  const float e = em(), thick = std::max(2.0f, 0.2f * e);
  for (const SceneObject& o : scene.objects) {
    std::vector<std::uint32_t> all = o.nodes.particles;
    for (const auto& set : o.nodes.anchor_sets) all.insert(all.end(), set.begin(), set.end());
    std::vector<Vec3d> fixed, start, now, loaded;
    double radius = 0;
    Vec3d force{};
    for (std::uint32_t i : all) {
      if (nodes.fixed[i]) fixed.push_back(state.position[i]);
      if (nodes.kind[i] == NodeKind::particle) {
        start.push_back(nodes.position[i]);
        now.push_back(state.position[i]);
        radius = std::max(radius, nodes.radius[i]);
        if (i < scene.loads.size() && norm(scene.loads[i]) > 0) {
          loaded.push_back(state.position[i]);
          force += scene.loads[i];
        }
      }
    }
    if (now.empty()) continue;
    const Vec3d clamp = centroid(fixed);
    if (!fixed.empty()) {
      // The straight line it started on: from the clamp to the start's farthest particle.
      Vec3d far = clamp;
      for (const Vec3d& p : start)
        if (norm(p - clamp) > norm(far - clamp)) far = p;
      const auto a = on_screen(s, clamp, width, height), b = on_screen(s, far, width, height);
      if (a && b) dashed(d, *a, *b, colour(style.clamp), std::max(1.0f, 0.12f * e), 0.5f * e);
      // The wall: across the object's axis on screen, at the clamp, hatched on the far side.
      const auto c = on_screen(s, clamp, width, height),
                 m = on_screen(s, centroid(now), width, height);
      if (c && m) {
        double spread = 0;
        for (const Vec3d& p : fixed) spread = std::max(spread, norm(p - clamp));
        ImVec2 axis = *m - *c;
        axis = length(axis) > 1 ? axis * (1 / length(axis)) : ImVec2(1, 0);
        const ImVec2 across(-axis.y, axis.x);
        const float half = pixels(s, clamp, spread + radius, width, height) + 0.5f * e;
        const ImVec2 w0 = *c + across * half, w1 = *c - across * half;
        d.AddLine(w0, w1, colour(style.clamp), thick);
        const float gap = 0.6f * e;
        for (float t = 0; t <= 2 * half; t += gap) {
          const ImVec2 p = w0 - across * t;
          d.AddLine(p, p - axis * gap - across * gap, colour(style.clamp),
                    std::max(1.0f, 0.1f * e));
        }
      }
    }
    if (!loaded.empty() && norm(force) > 0) {
      // The arrow ends on the loaded particles and points along the force.
      const Vec3d at = centroid(loaded);
      const auto p = on_screen(s, at, width, height),
                 q = on_screen(s, at + normalized(force) * (radius + 1), width, height);
      if (!p || !q || length(*q - *p) < 0.5f) continue;
      const ImVec2 dir = (*q - *p) * (1 / length(*q - *p));
      const ImVec2 normal(-dir.y, dir.x);
      const ImVec2 tip = *p - dir * (pixels(s, at, radius, width, height) + 0.3f * e);
      const ImVec2 tail = tip - dir * (5 * e);
      d.AddLine(tail, tip - dir * (0.8f * e), colour(style.load), thick * 1.5f);
      d.AddTriangleFilled(tip, tip - dir * e + normal * (0.5f * e),
                          tip - dir * e - normal * (0.5f * e), colour(style.load));
      char sim[48];
      std::snprintf(sim, sizeof sim, "%.3g (sim. units)", norm(force));
      const std::string label = std::string("F = ").append(
          physical(scene.units) ? si_quantity(scene.units.force_n(norm(force)), "N") : sim);
      const ImVec2 size = text_size(label);
      // Beside the tail: left of a steep arrow, above a flat one.
      const ImVec2 at_label = std::abs(dir.y) > std::abs(dir.x)
                                  ? tail - ImVec2(size.x + 0.6f * e, 0.5f * size.y) -
                                        dir * (0.5f * size.y)
                                  : tail - ImVec2(0.5f * size.x, size.y + 0.6f * e);
      d.AddRectFilled(at_label - ImVec2(0.2f * e, 0.1f * e),
                      at_label + size + ImVec2(0.2f * e, 0.1f * e),
                      colour(style.box, style.box_alpha), 0.2f * e);
      d.AddText(at_label, colour(style.load), label.c_str());
    }
  }
}

}  // namespace tsg
