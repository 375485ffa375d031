#include "core/parameters.h"

#include <algorithm>
#include <array>
#include <charconv>

namespace tsg {

std::string Range::text() const {
  const bool low = min > -HUGE_VAL, high = max < HUGE_VAL;
  if (!low && !high) return "finite";
  if (!high) return std::string(min_open ? "> " : ">= ").append(number(min));
  if (!low) return std::string(max_open ? "< " : "<= ").append(number(max));
  if (!min_open && !max_open)
    return std::string("from ").append(number(min)).append(" to ").append(number(max));
  return std::string("in ")
      .append(min_open ? "(" : "[")
      .append(number(min))
      .append(", ")
      .append(number(max))
      .append(max_open ? ")" : "]");
}

std::string out_of_range(const Range& range, const std::vector<std::string>&, double value) {
  return range.contains(value) ? "" : range.text();
}

std::string out_of_range(const Range& range, const std::vector<std::string>&, Vec3d value) {
  for (double c : {value.x, value.y, value.z})
    if (!range.contains(c)) return "an array of 3 numbers, each " + range.text();
  return "";
}

std::string out_of_range(const Range& range, const std::vector<std::string>&, Size3 value) {
  for (std::uint32_t c : value)
    if (!range.contains(c)) return "an array of 3 whole numbers, each " + range.text();
  return "";
}

std::string out_of_range(const Range& range, const std::vector<std::string>& choices,
                         const Points& value) {
  for (const Vec3d& p : value)
    if (const std::string why = out_of_range(range, choices, p); !why.empty())
      return "an array of points, each " + why;
  return "";
}

std::string out_of_range(const Range&, const std::vector<std::string>& choices,
                         const std::string& value) {
  if (choices.empty() || std::find(choices.begin(), choices.end(), value) != choices.end())
    return "";
  std::string list;
  for (const std::string& c : choices) list += (list.empty() ? "" : ", ") + c;
  return "one of " + list;
}

std::string value_text(double v) {  // the shortest text that reads back as the same double
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
  return std::string(buf, end);
}
std::string value_text(std::uint64_t v) { return std::to_string(v); }
std::string value_text(int v) { return std::to_string(v); }
std::string value_text(bool v) { return v ? "true" : "false"; }
// "[a, b, c]" (built by appending: GCC 12 warns falsely of "literal" + string, bug 105329).
template <class T, class F>
std::string bracketed(const T& items, F&& text) {
  std::string out(1, '[');
  for (const auto& item : items) {
    if (out.size() > 1) out.append(", ");
    out.append(text(item));
  }
  return out.append("]");
}

std::string value_text(Vec3d v) {
  return bracketed(std::array<double, 3>{v.x, v.y, v.z}, [](double c) { return number(c); });
}
std::string value_text(const std::string& v) { return std::string(1, '"').append(v).append("\""); }
std::string value_text(const Size3& v) {
  return bracketed(v, [](std::uint32_t c) { return std::to_string(c); });
}
std::string value_text(const Points& v) {
  return bracketed(v, [](const Vec3d& p) { return value_text(p); });
}
std::string value_text(const Indices& v) {
  return bracketed(v, [](std::int64_t i) { return std::to_string(i); });
}

}  // namespace tsg
