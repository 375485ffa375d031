// The orbit camera: it looks at a target from a distance along a direction given by yaw and
// pitch. It makes the renderer's view and projection matrices, and project() / pixel_ray() map
// between the scene and window pixels (x to the right, y downwards from the top-left corner),
// for picking and tests.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "core/vec3.h"
#include "view/matrix.h"

namespace tsg {

struct Ray {
  Vec3d origin, direction;  // direction of unit length
};

struct Camera {
  Vec3d target{};
  double distance = 10;
  double yaw = 0, pitch = 0;  // radians; yaw about +y, pitch above the x-z plane
  double fov_y = 0.7;         // vertical field of view, radians
  double scene_radius = 10;   // sets the depth range

  Vec3d eye() const;
  Vec3d forward() const;  // from the eye to the target
  Vec3d right() const;
  Vec3d up() const;

  // Mouse motions in pixels of a viewport `height` pixels high.
  void orbit(double dx_px, double dy_px);
  void pan(double dx_px, double dy_px, int height);
  void zoom(double steps);  // > 0 moves closer
  // Scene length of one pixel at the target's depth.
  double pixel_size(int height) const;
};

// The reset view's direction: from the front, a little to the right and above.
inline constexpr double reset_yaw = 0.4, reset_pitch = 0.3;

// A camera that shows every point, looking along -z with a slight tilt (the reset view).
Camera frame_points(const std::vector<Vec3d>& points);

// A camera looking from (yaw, pitch) at the centre of the spheres' bounding box, as close as it
// can be with every sphere inside a picture of that aspect (width / height), `margin` of the
// half-width and half-height left free. Each sphere bounds the distance from below: its centre
// lies at least its radius inside each of the four planes of the shrunken frustum.
Camera fit_spheres(const std::vector<Vec3d>& centres, const std::vector<double>& radii, double yaw,
                   double pitch, double aspect, double margin = 0.06);

Mat4 view_matrix(const Camera& camera);
Mat4 projection_matrix(const Camera& camera, double aspect);

// Window pixel of a scene point, or nothing when it lies behind the eye.
std::optional<std::array<double, 2>> project(const Camera& camera, Vec3d point, int width,
                                             int height);
// The ray from the eye through the centre of window pixel (px, py).
Ray pixel_ray(const Camera& camera, double px, double py, int width, int height);

}  // namespace tsg
