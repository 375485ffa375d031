#include "model/centre_line.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"

namespace tsg {
namespace {

constexpr int samples_per_segment = 64;

Vec3d catmull_rom(Vec3d p0, Vec3d p1, Vec3d p2, Vec3d p3, double t) {
  const double t2 = t * t, t3 = t2 * t;
  return 0.5 * ((2.0 * p1) + (p2 - p0) * t + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * t2 +
                (3.0 * p1 - p0 - 3.0 * p2 + p3) * t3);
}

// Any unit vector perpendicular to t.
Vec3d perpendicular(Vec3d t) {
  const Vec3d axis = std::abs(t.x) < 0.9 ? Vec3d{1, 0, 0} : Vec3d{0, 1, 0};
  return normalized(axis - t * dot(axis, t));
}

}  // namespace

CentreLine CentreLine::straight(Vec3d origin, Vec3d direction) {
  const Vec3d d = normalized(direction);
  if (!(norm(d) > 0.5) || !is_finite(origin))
    throw ParameterError("straight filament: direction must be a finite non-zero vector");
  CentreLine line;
  line.points_ = {origin, origin + d};  // continued along d beyond both ends
  line.arc_ = {0, 1};
  line.bounded_ = false;
  return line;
}

CentreLine CentreLine::path(const std::vector<Vec3d>& points, bool smooth) {
  if (points.size() < 2) throw ParameterError("path: needs at least 2 points");
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!is_finite(points[i]))
      throw ParameterError("path: point " + std::to_string(i) + " is not finite");
    if (i > 0 && norm(points[i] - points[i - 1]) < 1e-9)
      throw ParameterError("path: points " + std::to_string(i - 1) + " and " + std::to_string(i) +
                           " coincide");
  }
  CentreLine line;
  if (!smooth) {
    line.points_ = points;
  } else {
    const std::size_t n = points.size();
    auto at = [&](std::ptrdiff_t i) {  // end points mirrored so the curve ends on them
      if (i < 0) return 2.0 * points[0] - points[1];
      if (i >= std::ptrdiff_t(n)) return 2.0 * points[n - 1] - points[n - 2];
      return points[std::size_t(i)];
    };
    for (std::size_t i = 0; i + 1 < n; ++i)
      for (int k = 0; k < samples_per_segment; ++k)
        line.points_.push_back(catmull_rom(at(std::ptrdiff_t(i) - 1), points[i], points[i + 1],
                                           at(std::ptrdiff_t(i) + 2),
                                           double(k) / samples_per_segment));
    line.points_.push_back(points.back());
  }
  line.arc_.assign(line.points_.size(), 0.0);
  for (std::size_t i = 1; i < line.points_.size(); ++i)
    line.arc_[i] = line.arc_[i - 1] + norm(line.points_[i] - line.points_[i - 1]);
  return line;
}

Vec3d CentreLine::point(double s) const {
  const std::size_t last = points_.size() - 1;
  if (s <= 0) return points_[0] + tangent(0) * s;
  if (s >= arc_[last]) return points_[last] + tangent(arc_[last]) * (s - arc_[last]);
  const std::size_t i = std::size_t(std::upper_bound(arc_.begin(), arc_.end(), s) - arc_.begin());
  const double t = (s - arc_[i - 1]) / (arc_[i] - arc_[i - 1]);
  return points_[i - 1] + (points_[i] - points_[i - 1]) * t;
}

Vec3d CentreLine::tangent(double s) const {
  const std::size_t last = points_.size() - 1;
  if (s <= 0) return normalized(points_[1] - points_[0]);
  if (s >= arc_[last]) return normalized(points_[last] - points_[last - 1]);
  // Averaged over half a diameter each side, so a polyline corner gets the mean direction.
  const double h = 0.5;
  return normalized(point(std::min(s + h, arc_[last])) - point(std::max(s - h, 0.0)));
}

std::vector<Frame> CentreLine::frames(const std::vector<double>& arc_lengths) const {
  std::vector<Frame> out;
  Vec3d normal{};
  for (double s : arc_lengths) {
    Frame f;
    f.point = point(s);
    f.tangent = tangent(s);
    normal = out.empty() ? perpendicular(f.tangent)
                         : normalized(normal - f.tangent * dot(normal, f.tangent));
    if (norm(normal) < 0.5) normal = perpendicular(f.tangent);  // the curve turned back
    f.normal = normal;
    f.binormal = cross(f.tangent, f.normal);
    out.push_back(f);
  }
  return out;
}

}  // namespace tsg
