#include "molecule/kmeans.h"

#include <limits>
#include <random>
#include <string>

#include "core/error.h"

namespace tsg {
namespace {

double distance2(const Feature& a, const Feature& b) {
  double d = 0;
  for (int i = 0; i < 4; ++i) d += (a[i] - b[i]) * (a[i] - b[i]);
  return d;
}

double unit(std::mt19937_64& g) { return double(g() >> 11) * 0x1.0p-53; }

}  // namespace

KMeansResult kmeans(const std::vector<Feature>& points, std::uint32_t k, std::uint64_t seed,
                    int max_iterations) {
  if (k == 0 || k > points.size())
    throw ParameterError("k-means: k must be from 1 to the number of points (" +
                         std::to_string(points.size()) + "), got " + std::to_string(k));
  std::mt19937_64 g(seed);
  KMeansResult r;
  // k-means++: each next centre drawn with probability proportional to the squared distance
  // to the nearest centre chosen so far.
  r.centre.push_back(points[std::size_t(unit(g) * double(points.size()))]);
  std::vector<double> nearest(points.size(), std::numeric_limits<double>::max());
  while (r.centre.size() < k) {
    double total = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      nearest[i] = std::min(nearest[i], distance2(points[i], r.centre.back()));
      total += nearest[i];
    }
    double pick = unit(g) * total;
    std::size_t chosen = points.size() - 1;
    for (std::size_t i = 0; i < points.size(); ++i)
      if ((pick -= nearest[i]) <= 0) {
        chosen = i;
        break;
      }
    r.centre.push_back(points[chosen]);
  }
  r.label.assign(points.size(), 0);
  for (r.iterations = 1; r.iterations <= max_iterations; ++r.iterations) {
    bool changed = false;
    for (std::size_t i = 0; i < points.size(); ++i) {
      std::uint32_t best = 0;
      double best_d = std::numeric_limits<double>::max();
      for (std::uint32_t c = 0; c < k; ++c)
        if (const double d = distance2(points[i], r.centre[c]); d < best_d) best_d = d, best = c;
      changed = changed || best != r.label[i] || r.iterations == 1;
      r.label[i] = best;
    }
    std::vector<Feature> sum(k, Feature{});
    std::vector<std::size_t> count(k, 0);
    for (std::size_t i = 0; i < points.size(); ++i) {
      for (int d = 0; d < 4; ++d) sum[r.label[i]][d] += points[i][d];
      ++count[r.label[i]];
    }
    for (std::uint32_t c = 0; c < k; ++c)
      if (count[c])  // an emptied cluster keeps its centre
        for (int d = 0; d < 4; ++d) r.centre[c][d] = sum[c][d] / double(count[c]);
    if (!changed) break;
  }
  return r;
}

}  // namespace tsg
