#include "python/convert.h"

#include <cmath>

#include "core/error.h"

namespace tsg::python {
namespace {

[[noreturn]] void refuse(py::handle h, const char* key, const char* what) {
  throw ParameterError(std::string(key) + " must be " + what + ", got " + std::string(py::repr(h)));
}

double number(py::handle h, const char* key) {
  if (py::isinstance<py::bool_>(h) || !(py::isinstance<py::float_>(h) ||
                                        py::isinstance<py::int_>(h) || py::hasattr(h, "__float__")))
    refuse(h, key, "a number");
  return h.cast<double>();
}

template <class T>
T whole(py::handle h, const char* key, double lo, double hi) {
  const double v = number(h, key);
  if (v != std::floor(v) || v < lo || v > hi) refuse(h, key, "a whole number in range");
  return T(v);
}

Vec3d vector3(py::handle h, const char* key) {
  if (py::isinstance<py::str>(h) || !py::isinstance<py::sequence>(h) || py::len(h) != 3)
    refuse(h, key, "three numbers [x, y, z]");
  py::sequence s = py::reinterpret_borrow<py::sequence>(h);
  return {number(s[0], key), number(s[1], key), number(s[2], key)};
}

py::sequence sequence(py::handle h, const char* key) {
  if (py::isinstance<py::str>(h) || !py::isinstance<py::sequence>(h)) refuse(h, key, "a list");
  return py::reinterpret_borrow<py::sequence>(h);
}

}  // namespace

void from_python(py::handle h, double& out, const char* key) { out = number(h, key); }
void from_python(py::handle h, std::uint32_t& out, const char* key) {
  out = whole<std::uint32_t>(h, key, 0, 4294967295.0);
}
void from_python(py::handle h, std::uint64_t& out, const char* key) {
  out = whole<std::uint64_t>(h, key, 0, 1.8e19);
}
void from_python(py::handle h, int& out, const char* key) {
  out = whole<int>(h, key, -2147483648.0, 2147483647.0);
}
void from_python(py::handle h, bool& out, const char* key) {
  if (!py::isinstance<py::bool_>(h)) refuse(h, key, "True or False");
  out = h.cast<bool>();
}
void from_python(py::handle h, std::string& out, const char* key) {
  if (!py::isinstance<py::str>(h)) refuse(h, key, "a string");
  out = h.cast<std::string>();
}
void from_python(py::handle h, Vec3d& out, const char* key) { out = vector3(h, key); }
void from_python(py::handle h, Size3& out, const char* key) {
  if (py::isinstance<py::str>(h) || !py::isinstance<py::sequence>(h) || py::len(h) != 3)
    refuse(h, key, "three whole numbers");
  py::sequence s = py::reinterpret_borrow<py::sequence>(h);
  for (int i = 0; i < 3; ++i) out[i] = whole<std::uint32_t>(s[i], key, 0, 4294967295.0);
}
void from_python(py::handle h, Points& out, const char* key) {
  out.clear();
  for (py::handle p : sequence(h, key)) out.push_back(vector3(p, key));
}
void from_python(py::handle h, Indices& out, const char* key) {
  out.clear();
  for (py::handle i : sequence(h, key)) out.push_back(whole<std::int64_t>(i, key, -9.2e18, 9.2e18));
}

py::object to_python(const nlohmann::json& doc) {
  return py::module_::import("json").attr("loads")(doc.dump());
}

}  // namespace tsg::python
