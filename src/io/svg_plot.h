// Small line and point plots as SVG, for the mechanics jobs' figures (a picture where a person
// would rather look than read). Written atomically.
#pragma once

#include <string>
#include <vector>

namespace tsg {

struct PlotSeries {
  std::string name;
  std::vector<double> x, y;
  bool points = false;  // markers instead of a line
};

struct Plot {
  std::string title, x_label, y_label;
  bool log_x = false, log_y = false;
  std::vector<PlotSeries> series;
};

// Throws std::runtime_error naming the file when it cannot be written.
void write_svg(const std::string& path, const Plot& plot);

}  // namespace tsg
