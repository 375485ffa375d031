// The scale bar of the overlay: a round length in SI (1, 2 or 5 times a power of ten) about as
// long on screen as asked, and its label with a metric prefix; and any SI quantity with a
// prefix (the loads' forces, speeds), written once here.
#pragma once

#include <string>

namespace tsg {

struct ScaleBar {
  double metres = 0;  // the length shown
  double pixels = 0;  // its length on screen
  std::string label;  // e.g. "200 nm"
};

// `metres_per_pixel` at the depth of the camera's target; the bar is at most `max_pixels` long.
ScaleBar scale_bar(double metres_per_pixel, double max_pixels);

// "3.2 pN", "12 \u00b5m/s": three significant digits, a prefix from p to k (UTF-8 micro sign).
std::string si_quantity(double value, const std::string& unit);

}  // namespace tsg
