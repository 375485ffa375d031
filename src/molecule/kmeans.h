// k-means clustering (k-means++ start, Lloyd iterations) for coarse-graining molecules over
// (x, y, z, B). Deterministic for a seed.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace tsg {

using Feature = std::array<double, 4>;

struct KMeansResult {
  std::vector<std::uint32_t> label;  // cluster of each point
  std::vector<Feature> centre;
  int iterations = 0;
};

// Throws ParameterError when k is 0 or larger than the number of points.
KMeansResult kmeans(const std::vector<Feature>& points, std::uint32_t k, std::uint64_t seed,
                    int max_iterations = 300);

}  // namespace tsg
