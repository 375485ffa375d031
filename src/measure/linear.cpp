#include "measure/linear.h"

#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace tsg {

Stiffness stiffness_matrix(const System& system) {
  const Nodes& n = system.nodes;
  Stiffness s;
  s.unknown.assign(n.size(), -1);
  std::ptrdiff_t rows = 0;
  for (std::size_t i = 0; i < n.size(); ++i)
    if (!n.fixed[i]) s.unknown[i] = 3 * rows++;
  std::vector<Eigen::Triplet<double>> t;
  auto add = [&](std::uint32_t i, std::uint32_t j, double k, Vec3d d) {
    if (s.unknown[i] < 0) return;
    const double dd[3] = {d.x, d.y, d.z};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        const double v = k * dd[a] * dd[b];
        t.emplace_back(s.unknown[i] + a, s.unknown[i] + b, v);
        if (s.unknown[j] >= 0) t.emplace_back(s.unknown[i] + a, s.unknown[j] + b, -v);
      }
  };
  for (const Spring& sp : system.springs) {
    const Vec3d d = normalized(n.position[sp.b] - n.position[sp.a]);
    add(sp.a, sp.b, sp.k_a, d);
    add(sp.b, sp.a, sp.k_b, d);
  }
  s.K.resize(3 * rows, 3 * rows);
  s.K.setFromTriplets(t.begin(), t.end());
  return s;
}

std::vector<Vec3d> static_displacement(const System& system, const std::vector<Vec3d>& force) {
  Stiffness s = stiffness_matrix(system);
  double k_max = 0;
  for (const Spring& sp : system.springs) k_max = std::max({k_max, sp.k_a, sp.k_b});
  Eigen::SparseMatrix<double> I(s.K.rows(), s.K.cols());
  I.setIdentity();
  const Eigen::SparseMatrix<double> A = s.K + (1e-12 * k_max) * I;
  Eigen::VectorXd f = Eigen::VectorXd::Zero(s.K.rows());
  for (std::size_t i = 0; i < force.size(); ++i)
    if (s.unknown[i] >= 0) f.segment<3>(s.unknown[i]) << force[i].x, force[i].y, force[i].z;
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(A);
  if (lu.info() != Eigen::Success)
    throw NumericalError("static solve: the spring network could not be factorised", 0, 0);
  const Eigen::VectorXd u = lu.solve(f);
  std::vector<Vec3d> out(system.nodes.size());
  for (std::size_t i = 0; i < out.size(); ++i)
    if (s.unknown[i] >= 0) out[i] = {u[s.unknown[i]], u[s.unknown[i] + 1], u[s.unknown[i] + 2]};
  return out;
}

double stiffest_mode(const System& system) {
  const Stiffness s = stiffness_matrix(system);
  if (s.K.rows() == 0) return 0;
  // Power iteration from a fixed, generic start, until the estimate changes by less than 1e-6
  // relative (at most 2000 steps); the stiffest mode is a local one, well separated.
  Eigen::VectorXd v(s.K.rows());
  for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = std::sin(1.0 + 0.7 * double(i));
  double lambda = 0;
  for (int it = 0; it < 2000; ++it) {
    const Eigen::VectorXd w = s.K * v;
    const double next = v.dot(w) / v.dot(v);
    if (it > 10 && std::abs(next - lambda) < 1e-6 * std::abs(next)) return next;
    lambda = next;
    const double norm_w = w.norm();
    if (norm_w == 0) return 0;
    v = w / norm_w;
  }
  return lambda;
}

}  // namespace tsg
