#include "view/scale_bar.h"

#include <cmath>
#include <cstdio>
#include <iterator>

namespace tsg {
namespace {

struct Prefix {
  double scale;
  const char* name;
};
constexpr Prefix prefixes[] = {{1e3, "k"},  {1, ""},      {1e-3, "m"},  {1e-6, "\u00b5"},
                               {1e-9, "n"}, {1e-12, "p"}, {1e-15, "f"}, {1e-18, "a"}};

// The largest prefix not larger than |value| (the smallest for smaller values).
const Prefix& prefix_for(double value) {
  for (const Prefix& q : prefixes)
    if (std::abs(value) >= 0.999 * q.scale) return q;
  return *(std::end(prefixes) - 1);
}

std::string with_prefix(const char* format, double value, const std::string& unit) {
  const Prefix& p = value == 0 ? prefixes[1] : prefix_for(value);
  char label[48];
  std::snprintf(label, sizeof label, format, value / p.scale);
  return std::string(label).append(" ").append(p.name).append(unit);
}

}  // namespace

ScaleBar scale_bar(double metres_per_pixel, double max_pixels) {
  const double longest = metres_per_pixel * max_pixels;
  const double decade = std::pow(10.0, std::floor(std::log10(longest)));
  double m = decade;
  for (double step : {2.0, 5.0})
    if (step * decade <= longest) m = step * decade;
  return {m, m / metres_per_pixel, with_prefix("%g", m, "m")};
}

std::string si_quantity(double value, const std::string& unit) {
  return with_prefix("%.3g", value, unit);
}

}  // namespace tsg
