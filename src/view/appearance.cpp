#include "view/appearance.h"

#include <algorithm>
#include <cmath>

namespace tsg {

const char* to_string(ColourBy c) {
  switch (c) {
    case ColourBy::object: return "object";
    case ColourBy::strain: return "strain";
    case ColourBy::speed: return "speed";
    case ColourBy::b_factor: return "B-factor";
  }
  return "?";
}

ColourBy next(ColourBy c) { return ColourBy((int(c) + 1) % 4); }

Rgb diverging(double t) {
  const float s = float(std::clamp(t, 0.0, 1.0));
  const Rgb blue{0.23f, 0.30f, 0.75f}, white{0.87f, 0.87f, 0.87f}, red{0.71f, 0.02f, 0.15f};
  const Rgb& a = s < 0.5f ? blue : white;
  const Rgb& b = s < 0.5f ? white : red;
  const float u = s < 0.5f ? 2 * s : 2 * s - 1;
  return {a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1]), a[2] + u * (b[2] - a[2])};
}

namespace {

// Well separated hues for object ids (golden-ratio steps around the colour wheel).
Rgb object_colour(std::uint32_t id) {
  const double h = std::fmod(0.12 + 0.618033988749895 * id, 1.0) * 6;
  const double s = 0.65, v = 0.9;
  const double f = h - std::floor(h), p = v * (1 - s), q = v * (1 - s * f),
               t = v * (1 - s * (1 - f));
  switch (int(h)) {
    case 0: return {float(v), float(t), float(p)};
    case 1: return {float(q), float(v), float(p)};
    case 2: return {float(p), float(v), float(t)};
    case 3: return {float(p), float(q), float(v)};
    case 4: return {float(t), float(p), float(v)};
    default: return {float(v), float(p), float(q)};
  }
}

}  // namespace

std::vector<Rgb> node_colours(const Scene& scene, const NodeState& state, ColourBy by) {
  const Nodes& nodes = scene.system.nodes;
  const Rgb grey{0.6f, 0.6f, 0.6f};
  std::vector<Rgb> c(nodes.size(), grey);
  switch (by) {
    case ColourBy::object:
      for (std::size_t i = 0; i < c.size(); ++i) c[i] = object_colour(nodes.object[i]);
      break;
    case ColourBy::strain: {
      std::vector<double> sum(c.size(), 0);
      std::vector<std::uint32_t> count(c.size(), 0);
      for (const Spring& s : scene.system.springs) {
        if (s.rest <= 0) continue;
        const double e = std::abs(norm(state.position[s.a] - state.position[s.b]) - s.rest) /
                         s.rest;
        sum[s.a] += e, sum[s.b] += e;
        ++count[s.a], ++count[s.b];
      }
      for (std::size_t i = 0; i < c.size(); ++i)
        if (count[i]) c[i] = diverging(0.5 + 0.5 * (sum[i] / count[i]) / 0.05);
      break;
    }
    case ColourBy::speed: {
      double top = 0;
      for (const Vec3d& v : state.velocity) top = std::max(top, norm(v));
      for (std::size_t i = 0; i < c.size(); ++i)
        c[i] = diverging(top > 0 ? norm(state.velocity[i]) / top : 0);
      break;
    }
    case ColourBy::b_factor:
      for (const SceneObject& o : scene.objects) {
        if (o.nodes.b_factor.empty()) continue;
        const auto [lo, hi] = std::minmax_element(o.nodes.b_factor.begin(), o.nodes.b_factor.end());
        const double range = *hi - *lo;
        for (std::size_t k = 0; k < o.nodes.particles.size(); ++k)
          c[o.nodes.particles[k]] = diverging(range > 0 ? (o.nodes.b_factor[k] - *lo) / range
                                                        : 0.5);
      }
      break;
  }
  return c;
}

DrawList make_draw_list(const System& system, const NodeState& state,
                        const std::vector<Rgb>& colours, bool structure) {
  DrawList d;
  const Nodes& nodes = system.nodes;
  d.spheres.reserve(nodes.size());
  d.sphere_colours.reserve(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const bool anchor = nodes.kind[i] == NodeKind::anchor;
    if (anchor && !structure) continue;
    const Vec3d& x = state.position[i];
    d.spheres.push_back(
        {float(x.x), float(x.y), float(x.z), float(anchor ? anchor_draw_radius : nodes.radius[i])});
    d.sphere_colours.push_back(anchor ? Rgb{0.55f, 0.55f, 0.55f} : colours[i]);
  }
  if (structure) {
    d.line_ends.reserve(2 * system.springs.size());
    for (const Spring& s : system.springs)
      for (std::uint32_t n : {s.a, s.b}) {
        const Vec3d& x = state.position[n];
        d.line_ends.push_back({float(x.x), float(x.y), float(x.z)});
      }
  }
  return d;
}

}  // namespace tsg
