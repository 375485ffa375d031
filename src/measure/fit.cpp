#include "measure/fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace tsg {

double EiFunction::operator()(const TensegrityParams& p) const {
  return c[0] * (p.k_aa + c[1]) * p.k_ap * std::pow(p.anchor_distance, c[2]) *
         (p.n_sections + c[3]) * std::pow(p.section_length, c[4]) * (p.bridge + c[5]);
}

namespace {

struct Data {
  std::vector<TensegrityParams> p;
  std::vector<double> y;  // log EI
};

// For the non-linear offsets (c1, c3, c5): the least-squares c0, c2, c4 and the residual.
double project(const Data& d, double c1, double c3, double c5, EiFunction& f) {
  const Eigen::Index n = Eigen::Index(d.p.size());
  Eigen::MatrixXd A(n, 3);
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const TensegrityParams& p = d.p[std::size_t(i)];
    const double known = std::log(p.k_aa + c1) + std::log(p.k_ap) + std::log(p.n_sections + c3) +
                         std::log(p.bridge + c5);
    A(i, 0) = 1;
    A(i, 1) = std::log(p.anchor_distance);
    A(i, 2) = std::log(double(p.section_length));
    b[i] = d.y[std::size_t(i)] - known;
  }
  const Eigen::Vector3d x = A.colPivHouseholderQr().solve(b);
  f.c = {std::exp(x[0]), c1, x[1], c3, x[2], c5};
  return (A * x - b).squaredNorm();
}

}  // namespace

FitReport fit_ei_function(const std::vector<TensegrityParams>& params,
                          const std::vector<double>& ei_sim, std::size_t hold_every) {
  if (params.size() != ei_sim.size() || params.size() < 8)
    throw ParameterError("fit: needs at least 8 measured points");
  const auto left_out = [&](std::size_t i) {
    return hold_every > 1 && i % hold_every == hold_every - 1;
  };
  Data fit, held;
  std::vector<double> held_ei;
  for (std::size_t i = 0; i < params.size(); ++i) {
    if (left_out(i)) {
      held.p.push_back(params[i]);
      held_ei.push_back(ei_sim[i]);
    } else {
      fit.p.push_back(params[i]);
      fit.y.push_back(std::log(ei_sim[i]));
    }
  }
  double min_kaa = HUGE_VAL, min_ns = HUGE_VAL, min_b = HUGE_VAL;
  for (const TensegrityParams& p : params)
    min_kaa = std::min(min_kaa, p.k_aa), min_ns = std::min(min_ns, double(p.n_sections)),
    min_b = std::min(min_b, double(p.bridge));
  // Offsets must keep every factor positive; outside that the cost is infinite.
  auto cost = [&](const std::array<double, 3>& v) {
    if (v[0] <= -min_kaa || v[1] <= -min_ns || v[2] <= -min_b) return HUGE_VAL;
    EiFunction f;
    return project(fit, v[0], v[1], v[2], f);
  };
  // Nelder-Mead over (c1, c3, c5) from the thesis's values (0.04, 3.27, 0.97).
  std::array<std::array<double, 3>, 4> simplex = {
      {{0.04, 3.27, 0.97}, {0.1, 3.27, 0.97}, {0.04, 5.0, 0.97}, {0.04, 3.27, 2.0}}};
  std::array<double, 4> value;
  for (int k = 0; k < 4; ++k) value[k] = cost(simplex[k]);
  for (int it = 0; it < 2000; ++it) {
    std::array<int, 4> order = {0, 1, 2, 3};
    std::sort(order.begin(), order.end(), [&](int a, int b) { return value[a] < value[b]; });
    const int best = order[0], worst = order[3], second = order[2];
    if (std::abs(value[worst] - value[best]) < 1e-14 * (1 + value[best])) break;
    std::array<double, 3> centre{};
    for (int k : {order[0], order[1], order[2]})
      for (int j = 0; j < 3; ++j) centre[j] += simplex[k][j] / 3;
    auto along = [&](double t) {
      std::array<double, 3> x;
      for (int j = 0; j < 3; ++j) x[j] = centre[j] + t * (simplex[worst][j] - centre[j]);
      return x;
    };
    const auto reflected = along(-1);
    const double fr = cost(reflected);
    if (fr < value[best]) {
      const auto expanded = along(-2);
      const double fe = cost(expanded);
      if (fe < fr)
        simplex[worst] = expanded, value[worst] = fe;
      else
        simplex[worst] = reflected, value[worst] = fr;
    } else if (fr < value[second]) {
      simplex[worst] = reflected, value[worst] = fr;
    } else {
      const auto contracted = along(0.5);
      const double fc = cost(contracted);
      if (fc < value[worst]) {
        simplex[worst] = contracted, value[worst] = fc;
      } else {  // shrink towards the best
        for (int k = 0; k < 4; ++k)
          if (k != best) {
            for (int j = 0; j < 3; ++j) simplex[k][j] = 0.5 * (simplex[k][j] + simplex[best][j]);
            value[k] = cost(simplex[k]);
          }
      }
    }
  }
  const int best = int(std::min_element(value.begin(), value.end()) - value.begin());
  FitReport r;
  const double sse = project(fit, simplex[best][0], simplex[best][1], simplex[best][2], r.f);
  r.fitted = fit.p.size();
  r.held_out = held.p.size();
  r.rms_log_error = std::sqrt(sse / double(fit.p.size()));
  for (std::size_t i = 0; i < held.p.size(); ++i) {
    const double e = std::abs(r.f(held.p[i]) / held_ei[i] - 1);
    r.held_out_mean_error += e / double(held.p.size());
    r.held_out_max_error = std::max(r.held_out_max_error, e);
  }
  for (std::size_t i = 0; i < params.size(); ++i)
    r.points.push_back({ei_sim[i], r.f(params[i]), left_out(i)});
  return r;
}

FitReport fit_ei_to_study(const std::vector<SweepSeries>& series) {
  std::vector<TensegrityParams> params;
  std::vector<double> ei;
  for (const SweepSeries& s : series)
    for (std::size_t k = 0; k < s.x.size(); ++k)
      if (s.params[k].bridge <= 3) params.push_back(s.params[k]), ei.push_back(s.ei_sim[k]);
  return fit_ei_function(params, ei);
}

}  // namespace tsg
