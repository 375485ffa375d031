#include "view/scale_bar.h"

#include <cmath>
#include <cstdio>
#include <iterator>

namespace tsg {

ScaleBar scale_bar(double metres_per_pixel, double max_pixels) {
  const double longest = metres_per_pixel * max_pixels;
  const double decade = std::pow(10.0, std::floor(std::log10(longest)));
  double m = decade;
  for (double step : {2.0, 5.0})
    if (step * decade <= longest) m = step * decade;
  static const struct {
    double scale;
    const char* unit;
  } prefixes[] = {{1e3, "km"}, {1, "m"}, {1e-3, "mm"}, {1e-6, "um"}, {1e-9, "nm"}, {1e-12, "pm"}};
  const auto* p = std::end(prefixes) - 1;  // the smallest, unless a larger one fits
  for (const auto& q : prefixes)
    if (m >= 0.999 * q.scale) {
      p = &q;
      break;
    }
  char label[32];
  std::snprintf(label, sizeof label, "%g %s", m / p->scale, p->unit);
  return {m, m / metres_per_pixel, label};
}

}  // namespace tsg
