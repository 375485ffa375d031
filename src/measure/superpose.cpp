#include "measure/superpose.h"

#include <Eigen/Dense>
#include <cmath>

#include "core/error.h"

namespace tsg {

double superposed_rmsd(const std::vector<Vec3d>& a, const std::vector<Vec3d>& b) {
  if (a.size() != b.size() || a.empty())
    throw ParameterError("superposed_rmsd: needs two non-empty sets of the same size");
  const double n = double(a.size());
  Eigen::Vector3d ca = Eigen::Vector3d::Zero(), cb = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < a.size(); ++i) {
    ca += Eigen::Vector3d(a[i].x, a[i].y, a[i].z) / n;
    cb += Eigen::Vector3d(b[i].x, b[i].y, b[i].z) / n;
  }
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < a.size(); ++i)
    h += (Eigen::Vector3d(a[i].x, a[i].y, a[i].z) - ca) *
         (Eigen::Vector3d(b[i].x, b[i].y, b[i].z) - cb).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0) d(2, 2) = -1;  // no mirror
  const Eigen::Matrix3d r = svd.matrixV() * d * svd.matrixU().transpose();
  double sum = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    sum += (r * (Eigen::Vector3d(a[i].x, a[i].y, a[i].z) - ca) -
            (Eigen::Vector3d(b[i].x, b[i].y, b[i].z) - cb))
               .squaredNorm();
  return std::sqrt(sum / n);
}

}  // namespace tsg
