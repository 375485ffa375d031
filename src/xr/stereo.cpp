#include "xr/stereo.h"

#include <cmath>

namespace tsg {

Mat4 fov_projection(const Fov& fov, double n, double f) {
  const double l = std::tan(fov.left), r = std::tan(fov.right);
  const double u = std::tan(fov.up), d = std::tan(fov.down);
  const double w = r - l, h = u - d;
  Mat4 m{};
  m[0] = float(2 / w);
  m[5] = float(2 / h);
  m[8] = float((r + l) / w);
  m[9] = float((u + d) / h);
  m[10] = float(-(f + n) / (f - n));
  m[11] = -1;
  m[14] = float(-2 * f * n / (f - n));
  return m;
}

Mat4 multiply(const Mat4& a, const Mat4& b) {
  Mat4 out{};
  for (int col = 0; col < 4; ++col)
    for (int row = 0; row < 4; ++row) {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += double(a[k * 4 + row]) * double(b[col * 4 + k]);
      out[col * 4 + row] = float(s);
    }
  return out;
}

Mat4 eye_view(const Pose& eye, const RoomPlacement& placement) {
  // The inverse of the eye's rigid pose: R^T (q - p).
  const Quat inv = conjugate(eye.orientation);
  const Vec3d x = rotate(inv, {1, 0, 0}), y = rotate(inv, {0, 1, 0}), z = rotate(inv, {0, 0, 1});
  const Vec3d t = rotate(inv, eye.position * -1.0);
  const Mat4 room_to_eye{float(x.x), float(x.y), float(x.z), 0,  //
                         float(y.x), float(y.y), float(y.z), 0,  //
                         float(z.x), float(z.y), float(z.z), 0,  //
                         float(t.x), float(t.y), float(t.z), 1};
  return multiply(room_to_eye, placement.matrix());
}

}  // namespace tsg
