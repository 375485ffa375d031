// The centre line of a filament: a straight segment, a polyline, or a smooth curve through
// control points (Catmull-Rom). Gives points by arc length and a rotation-minimising frame, so
// that a curved filament is built with its curve as rest shape.
#pragma once

#include <cmath>
#include <vector>

#include "core/vec3.h"

namespace tsg {

struct Frame {
  Vec3d point, tangent, normal, binormal;  // tangent x normal = binormal
};

class CentreLine {
 public:
  // A straight line from `origin` along `direction` (any length, normalised here).
  static CentreLine straight(Vec3d origin, Vec3d direction);
  // Through the points in order; `smooth` passes a Catmull-Rom spline through them instead of
  // straight segments. Throws ParameterError for fewer than 2 points or repeated points.
  static CentreLine path(const std::vector<Vec3d>& points, bool smooth);

  // Arc length of a path; infinite for a straight line.
  double length() const { return bounded_ ? arc_.back() : HUGE_VAL; }
  // Point at arc length s; beyond either end the line continues along the end tangent.
  Vec3d point(double s) const;
  Vec3d tangent(double s) const;
  // Frames at increasing arc lengths, each normal parallel-transported from the previous one.
  std::vector<Frame> frames(const std::vector<double>& arc_lengths) const;

 private:
  std::vector<Vec3d> points_;  // dense polyline
  std::vector<double> arc_;    // arc length at each point
  bool bounded_ = true;
};

}  // namespace tsg
