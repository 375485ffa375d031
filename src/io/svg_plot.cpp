#include "io/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "io/atomic_file.h"

namespace tsg {
namespace {

constexpr double width = 640, height = 420, left = 80, right = 170, top = 40, bottom = 60;
const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b"};

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

}  // namespace

void write_svg(const std::string& path, const Plot& plot) {
  auto tx = [&](double v) { return plot.log_x ? std::log10(v) : v; };
  auto ty = [&](double v) { return plot.log_y ? std::log10(v) : v; };
  double x0 = HUGE_VAL, x1 = -HUGE_VAL, y0 = HUGE_VAL, y1 = -HUGE_VAL;
  for (const PlotSeries& s : plot.series)
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      if ((plot.log_x && s.x[k] <= 0) || (plot.log_y && s.y[k] <= 0)) continue;
      x0 = std::min(x0, tx(s.x[k])), x1 = std::max(x1, tx(s.x[k]));
      y0 = std::min(y0, ty(s.y[k])), y1 = std::max(y1, ty(s.y[k]));
    }
  if (!(x1 > x0)) x0 -= 0.5, x1 += 0.5;
  if (!(y1 > y0)) y0 -= 0.5, y1 += 0.5;
  const double pad = 0.05 * (y1 - y0);
  y0 -= pad, y1 += pad;
  const double pw = width - left - right, ph = height - top - bottom;
  auto px = [&](double v) { return left + (tx(v) - x0) / (x1 - x0) * pw; };
  auto py = [&](double v) { return top + ph - (ty(v) - y0) / (y1 - y0) * ph; };
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + num(width) +
                    "\" height=\"" + num(height) +
                    "\" font-family=\"sans-serif\" font-size=\"12\">\n"
                    "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg += "<text x=\"" + num(left) + "\" y=\"24\" font-size=\"14\">" + plot.title + "</text>\n";
  svg += "<rect x=\"" + num(left) + "\" y=\"" + num(top) + "\" width=\"" + num(pw) +
         "\" height=\"" + num(ph) + "\" fill=\"none\" stroke=\"#333\"/>\n";
  for (int k = 0; k <= 4; ++k) {  // ticks: 5 along each axis, in data units
    const double fx = x0 + (x1 - x0) * k / 4, fy = y0 + (y1 - y0) * k / 4;
    const double vx = plot.log_x ? std::pow(10, fx) : fx, vy = plot.log_y ? std::pow(10, fy) : fy;
    const double X = left + pw * k / 4, Y = top + ph - ph * k / 4;
    svg += "<text x=\"" + num(X) + "\" y=\"" + num(top + ph + 16) + "\" text-anchor=\"middle\">" +
           num(vx) + "</text>\n";
    svg += "<text x=\"" + num(left - 6) + "\" y=\"" + num(Y + 4) + "\" text-anchor=\"end\">" +
           num(vy) + "</text>\n";
  }
  svg += "<text x=\"" + num(left + pw / 2) + "\" y=\"" + num(height - 18) +
         "\" text-anchor=\"middle\">" + plot.x_label + "</text>\n";
  svg += "<text transform=\"translate(18," + num(top + ph / 2) +
         ") rotate(-90)\" text-anchor=\"middle\">" + plot.y_label + "</text>\n";
  for (std::size_t s = 0; s < plot.series.size(); ++s) {
    const PlotSeries& ser = plot.series[s];
    const std::string colour = colours[s % 6];
    std::string pts;
    for (std::size_t k = 0; k < ser.x.size(); ++k) {
      if ((plot.log_x && ser.x[k] <= 0) || (plot.log_y && ser.y[k] <= 0)) continue;
      if (ser.points)
        svg += "<circle cx=\"" + num(px(ser.x[k])) + "\" cy=\"" + num(py(ser.y[k])) +
               "\" r=\"3\" fill=\"" + colour + "\"/>\n";
      else
        pts += num(px(ser.x[k])) + "," + num(py(ser.y[k])) + " ";
    }
    if (!ser.points)
      svg += "<polyline fill=\"none\" stroke=\"" + colour + "\" stroke-width=\"2\" points=\"" +
             pts + "\"/>\n";
    const double ly = top + 14 + 18 * double(s);
    svg += "<rect x=\"" + num(width - right + 12) + "\" y=\"" + num(ly - 8) +
           "\" width=\"14\" height=\"4\" fill=\"" + colour + "\"/>\n<text x=\"" +
           num(width - right + 32) + "\" y=\"" + num(ly - 2) + "\">" + ser.name + "</text>\n";
  }
  svg += "</svg>\n";
  write_file_atomically(path, svg);
}

}  // namespace tsg
