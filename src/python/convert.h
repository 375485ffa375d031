// The values of parameter tables (core/parameters.h) and JSON documents as Python objects, and
// back: numbers, booleans and strings as themselves, vectors as tuples, point lists as lists of
// tuples.
#pragma once

#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>
#include <string>

#include "core/parameters.h"

namespace tsg::python {

namespace py = pybind11;

inline py::object to_python(double v) { return py::float_(v); }
inline py::object to_python(std::uint32_t v) { return py::int_(v); }
inline py::object to_python(std::uint64_t v) { return py::int_(v); }
inline py::object to_python(int v) { return py::int_(v); }
inline py::object to_python(bool v) { return py::bool_(v); }
inline py::object to_python(const std::string& v) { return py::str(v); }
inline py::object to_python(Vec3d v) { return py::make_tuple(v.x, v.y, v.z); }
inline py::object to_python(const Size3& v) { return py::make_tuple(v[0], v[1], v[2]); }
inline py::object to_python(const Points& v) {
  py::list out;
  for (const Vec3d& p : v) out.append(to_python(p));
  return out;
}
inline py::object to_python(const Indices& v) {
  py::list out;
  for (std::int64_t i : v) out.append(py::int_(i));
  return out;
}

// Throws ParameterError "<key> must be <what>, got <repr>" when `h` is not of the field's type.
void from_python(py::handle h, double& out, const char* key);
void from_python(py::handle h, std::uint32_t& out, const char* key);
void from_python(py::handle h, std::uint64_t& out, const char* key);
void from_python(py::handle h, int& out, const char* key);
void from_python(py::handle h, bool& out, const char* key);
void from_python(py::handle h, std::string& out, const char* key);
void from_python(py::handle h, Vec3d& out, const char* key);
void from_python(py::handle h, Size3& out, const char* key);
void from_python(py::handle h, Points& out, const char* key);
void from_python(py::handle h, Indices& out, const char* key);

// A JSON document as Python dicts, lists, numbers and strings (through Python's json module, so
// that numbers read back exactly as any JSON reader reads the file).
py::object to_python(const nlohmann::json& doc);

// Sets the field `key` of s from a Python value, checked against the field's type and range
// (ParameterError naming the key and the table). Unknown keys are refused with the valid ones.
TSG_MEMBER_ACCESS_BEGIN
template <class S>
void set_field(S& s, const std::string& key, py::handle value) {
  const Field<S>* f = parameters<S>().find(key);
  if (!f) {
    std::string keys;
    for (const Field<S>& g : parameters<S>().fields)
      keys += (keys.empty() ? "" : ", ") + std::string(g.key);
    throw ParameterError(std::string(parameters<S>().name) + ": no key '" + key +
                         "' (keys: " + keys + ")");
  }
  with_member(*f, s, [&](auto& member) {
    std::decay_t<decltype(member)> v = member;
    from_python(value, v, f->key);
    const std::string why = out_of_range(f->range, f->choices, v);
    if (!why.empty())
      throw ParameterError(std::string(f->key) + " must be " + why + ", got " + value_text(v));
    member = v;
  });
}
TSG_MEMBER_ACCESS_END

// Every field of a table as {key: value}.
TSG_MEMBER_ACCESS_BEGIN
template <class S>
py::dict fields_dict(const S& s) {
  py::dict out;
  for (const Field<S>& f : parameters<S>().fields)
    with_member(f, s, [&](const auto& v) { out[f.key] = to_python(v); });
  return out;
}
TSG_MEMBER_ACCESS_END

}  // namespace tsg::python
