#include "view/appearance.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "view/scale_bar.h"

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
      const std::vector<double> e = spring_strains(scene.system, state);
      for (std::size_t k = 0; k < e.size(); ++k) {
        const Spring& s = scene.system.springs[k];
        if (s.rest <= 0) continue;
        sum[s.a] += e[k], sum[s.b] += e[k];
        ++count[s.a], ++count[s.b];
      }
      for (std::size_t i = 0; i < c.size(); ++i)
        if (count[i]) c[i] = diverging((sum[i] / count[i]) / full_strain);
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

namespace {

std::string number(const char* format, double v) {
  char b[48];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

std::vector<Rgb> ramp() {
  std::vector<Rgb> r;
  for (int i = 0; i <= 32; ++i) r.push_back(diverging(i / 32.0));
  return r;
}

}  // namespace

Legend legend(const Scene& scene, const NodeState& state, ColourBy by) {
  Legend l;
  switch (by) {
    case ColourBy::object: {
      l.title = "objects";
      constexpr std::size_t listed = 6;
      // Each object, or with more than fit, each name with its count (a swarm's filaments; the
      // first one's colour).
      std::vector<std::pair<std::string, std::size_t>> names;
      for (const SceneObject& o : scene.objects) {
        auto it = std::find_if(names.begin(), names.end(),
                               [&](const auto& n) { return n.first == o.name; });
        if (it == names.end()) {
          names.emplace_back(o.name, 1);
          if (scene.objects.size() > listed && names.size() <= listed)
            l.swatches.emplace_back(object_colour(o.nodes.id), o.name);
        } else {
          ++it->second;
        }
        if (scene.objects.size() <= listed)
          l.swatches.emplace_back(object_colour(o.nodes.id),
                                  o.name + " #" + std::to_string(o.nodes.id));
      }
      if (scene.objects.size() > listed) {
        l.title = "objects, each in a colour of its own";
        for (std::size_t k = 0; k < l.swatches.size(); ++k)
          if (names[k].second > 1)
            l.swatches[k].second.append(" \u00d7 ").append(std::to_string(names[k].second));
        l.more = names.size() - l.swatches.size();
      }
      break;
    }
    case ColourBy::strain:
      l.title = "strain |l - l0| / l0";
      l.ramp = ramp();
      l.ramp_labels = {"0", number("%g %%", 50 * full_strain),
                       number(">= %g %%", 100 * full_strain)};
      break;
    case ColourBy::speed: {
      double top = 0;
      for (const Vec3d& v : state.velocity) top = std::max(top, norm(v));
      l.ramp = ramp();
      if (scene.units.real_time && !scene.environment.overdamped()) {
        l.title = "speed";
        const double si = scene.units.length_m(top) / scene.units.cycle_s;
        l.ramp_labels = {"0", si_quantity(si / 2, "m/s"), si_quantity(si, "m/s")};
      } else {
        l.title = "speed (simulation units)";
        l.ramp_labels = {"0", number("%.2g", top / 2), number("%.2g", top)};
      }
      break;
    }
    case ColourBy::b_factor: {
      l.title = "B-factor over each object's range";
      l.ramp = ramp();
      l.ramp_labels = {"low", "", "high"};
      const SceneObject* only = nullptr;
      int with = 0;
      for (const SceneObject& o : scene.objects)
        if (!o.nodes.b_factor.empty()) only = &o, ++with;
      if (with == 1) {  // one molecule: its range in Angstrom^2
        const auto [lo, hi] = std::minmax_element(only->nodes.b_factor.begin(),
                                                  only->nodes.b_factor.end());
        l.title = "B-factor (\u00c5\u00b2)";
        l.ramp_labels = {number("%.3g", *lo), number("%.3g", 0.5 * (*lo + *hi)),
                         number("%.3g", *hi)};
      } else if (with == 0) {
        l.title = "B-factor: none in this scene (grey)";
        l.ramp.clear();
      }
      break;
    }
  }
  return l;
}

std::vector<double> spring_strains(const System& system, const NodeState& state) {
  std::vector<double> e(system.springs.size(), 0);
  for (std::size_t k = 0; k < e.size(); ++k) {
    const Spring& s = system.springs[k];
    if (s.rest > 0)
      e[k] = std::abs(norm(state.position[s.a] - state.position[s.b]) - s.rest) / s.rest;
  }
  return e;
}

DrawList make_draw_list(const System& system, const NodeState& state,
                        const std::vector<Rgb>& colours, bool structure,
                        const std::vector<double>& strains) {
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
    d.line_colours.reserve(2 * system.springs.size());
    for (std::size_t k = 0; k < system.springs.size(); ++k) {
      const Spring& s = system.springs[k];
      const Rgb c = strains.empty() ? spring_colour : diverging(strains[k] / full_strain);
      for (std::uint32_t n : {s.a, s.b}) {
        const Vec3d& x = state.position[n];
        d.line_ends.push_back({float(x.x), float(x.y), float(x.z)});
        d.line_colours.push_back(c);
      }
    }
  }
  return d;
}

}  // namespace tsg
