#include "view/camera.h"

#include <algorithm>
#include <cmath>

namespace tsg {
namespace {

constexpr double max_pitch = 1.55;  // just short of straight up or down

double near_plane(const Camera& c) { return std::max(1e-3, 1e-3 * c.distance); }
double far_plane(const Camera& c) { return c.distance + 4 * c.scene_radius + 1; }

}  // namespace

Vec3d Camera::forward() const {
  // yaw = pitch = 0 looks along -z.
  return {-std::sin(yaw) * std::cos(pitch), -std::sin(pitch), -std::cos(yaw) * std::cos(pitch)};
}
Vec3d Camera::eye() const { return target - forward() * distance; }
Vec3d Camera::right() const { return normalized(cross(forward(), Vec3d{0, 1, 0})); }
Vec3d Camera::up() const { return cross(right(), forward()); }

void Camera::orbit(double dx_px, double dy_px) {
  yaw -= 0.008 * dx_px;
  pitch = std::clamp(pitch - 0.008 * dy_px, -max_pitch, max_pitch);
}

void Camera::pan(double dx_px, double dy_px, int height) {
  const double s = pixel_size(height);
  target += right() * (-dx_px * s) + up() * (dy_px * s);
}

void Camera::zoom(double steps) { distance = std::max(1e-2, distance * std::pow(0.9, steps)); }

double Camera::pixel_size(int height) const {
  return 2 * distance * std::tan(fov_y / 2) / double(std::max(height, 1));
}

Camera frame_points(const std::vector<Vec3d>& points) {
  Camera c;
  if (points.empty()) return c;
  Vec3d lo = points[0], hi = points[0];
  for (const Vec3d& p : points) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  c.target = (lo + hi) * 0.5;
  c.scene_radius = std::max(1.0, 0.5 * norm(hi - lo) + 1);
  c.distance = c.scene_radius / std::sin(c.fov_y / 2);
  c.pitch = reset_pitch;
  c.yaw = reset_yaw;
  return c;
}

Camera fit_spheres(const std::vector<Vec3d>& centres, const std::vector<double>& radii, double yaw,
                   double pitch, double aspect, double margin) {
  Camera c = frame_points(centres);
  c.yaw = yaw;
  c.pitch = std::clamp(pitch, -max_pitch, max_pitch);
  if (centres.empty()) return c;
  const Vec3d f = c.forward(), r = c.right(), u = c.up();
  const double ty = std::tan(c.fov_y / 2) * (1 - margin), tx = ty * aspect;
  // The plane |x| = t depth (t = tx or ty) is at distance (t depth - |x|) / sqrt(1 + t^2) from a
  // point: at least the radius, with depth = distance + (p - target) . f.
  double distance = 0, radius = 0;
  for (std::size_t i = 0; i < centres.size(); ++i) {
    const Vec3d q = centres[i] - c.target;
    const double rho = i < radii.size() ? radii[i] : 0, z = dot(q, f);
    distance = std::max({distance, (std::abs(dot(q, r)) + rho * std::sqrt(1 + tx * tx)) / tx - z,
                         (std::abs(dot(q, u)) + rho * std::sqrt(1 + ty * ty)) / ty - z,
                         1.05 * (rho - z)});  // the eye in front of every sphere
    radius = std::max(radius, norm(q) + rho);
  }
  c.distance = std::max(distance, 1e-2);
  c.scene_radius = std::max(1.0, radius + 1);
  return c;
}

Mat4 view_matrix(const Camera& c) {
  const Vec3d f = c.forward(), r = c.right(), u = c.up(), e = c.eye();
  return {float(r.x),        float(u.x),        float(-f.x),      0,  //
          float(r.y),        float(u.y),        float(-f.y),      0,  //
          float(r.z),        float(u.z),        float(-f.z),      0,  //
          float(-dot(r, e)), float(-dot(u, e)), float(dot(f, e)), 1};
}

Mat4 projection_matrix(const Camera& c, double aspect) {
  const double n = near_plane(c), f = far_plane(c);
  const double t = 1 / std::tan(c.fov_y / 2);
  return {float(t / aspect),
          0,
          0,
          0,  //
          0,
          float(t),
          0,
          0,  //
          0,
          0,
          float((f + n) / (n - f)),
          -1,
          0,
          0,
          float(2 * f * n / (n - f)),
          0};
}

std::optional<std::array<double, 2>> project(const Camera& c, Vec3d p, int width, int height) {
  const Vec3d d = p - c.eye();
  const double z = dot(d, c.forward());
  if (z <= near_plane(c)) return std::nullopt;
  const double t = std::tan(c.fov_y / 2);
  const double aspect = double(width) / double(height);
  const double x_ndc = dot(d, c.right()) / (z * t * aspect);
  const double y_ndc = dot(d, c.up()) / (z * t);
  return std::array<double, 2>{(x_ndc + 1) * 0.5 * width, (1 - y_ndc) * 0.5 * height};
}

Ray pixel_ray(const Camera& c, double px, double py, int width, int height) {
  const double t = std::tan(c.fov_y / 2);
  const double aspect = double(width) / double(height);
  const double x_ndc = 2 * px / width - 1, y_ndc = 1 - 2 * py / height;
  const Vec3d dir = c.forward() + c.right() * (x_ndc * t * aspect) + c.up() * (y_ndc * t);
  return {c.eye(), normalized(dir)};
}

}  // namespace tsg
