// Each eye's matrices for the renderer from what xrLocateViews gives: the projection of an
// asymmetric frustum from the four half-angles of XrFovf, and the view from the eye's pose in
// the room after the scene's placement (the view matrix then carries the placement's uniform
// scale, which the renderer reads off its first column).
#pragma once

#include "core/pose.h"
#include "view/matrix.h"
#include "xr/room.h"

namespace tsg {

// Half-angles of the field of view, radians, as XrFovf: left and down are negative for a
// frustum around the view axis.
struct Fov {
  double left = -0.8, right = 0.8, up = 0.8, down = -0.8;
};

// OpenGL clip space (z in -1..1), the eye looking along -z; near and far in room metres.
Mat4 fov_projection(const Fov& fov, double near_m, double far_m);
// Scene -> eye: the inverse of the eye's pose in the room, after the placement.
Mat4 eye_view(const Pose& eye, const RoomPlacement& placement);

Mat4 multiply(const Mat4& a, const Mat4& b);  // a b, column-major

}  // namespace tsg
