// C++ errors as Python exceptions with the same message: ParameterError (a ValueError),
// SceneError (a ParameterError with file, line and column), NumericalError (an ArithmeticError
// with node and cycle). Other std::exceptions keep pybind11's translation (RuntimeError, ...).
#include <regex>

#include "core/error.h"
#include "python/bindings.h"
#include "scene/scene.h"

namespace tsg::python {
namespace {

PyObject* parameter_error = nullptr;
PyObject* scene_error = nullptr;
PyObject* numerical_error = nullptr;

void raise(PyObject* type, const py::dict& attributes, const std::string& message) {
  py::object e = py::reinterpret_borrow<py::object>(type)(message);
  for (auto [key, value] : attributes) e.attr(key) = value;
  PyErr_SetObject(type, e.ptr());
}

PyObject* new_type(py::module_& m, const char* name, PyObject* base, const char* doc) {
  PyObject* type = PyErr_NewExceptionWithDoc((std::string("tensegrity.") + name).c_str(), doc, base,
                                             nullptr);
  if (!type) throw py::error_already_set();
  m.add_object(name, py::reinterpret_borrow<py::object>(type));
  return type;
}

}  // namespace

void bind_errors(py::module_& m) {
  parameter_error = new_type(m, "ParameterError", PyExc_ValueError,
                             "A parameter or input the engine refuses; the message names it.");
  scene_error = new_type(m, "SceneError", parameter_error,
                         "A scene the engine refuses: the message starts with file:line:column; "
                         "attributes file, line, column (line and column 0 when the error has "
                         "no place in the file) and reason.");
  numerical_error = new_type(m, "NumericalError", PyExc_ArithmeticError,
                             "The state became NaN or infinite: attributes node (the first bad "
                             "node) and cycle; the simulation stays at that cycle.");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const SceneError& e) {
      static const std::regex place(R"(^(.*?):(\d+):(\d+): ([\s\S]*)$)");
      std::smatch match;
      const std::string what = e.what();
      py::dict a;
      if (std::regex_match(what, match, place)) {
        a["file"] = match[1].str();
        a["line"] = std::stoi(match[2].str());
        a["column"] = std::stoi(match[3].str());
        a["reason"] = match[4].str();
      } else {
        a["file"] = "";
        a["line"] = 0;
        a["column"] = 0;
        a["reason"] = what;
      }
      raise(scene_error, a, what);
    } catch (const ParameterError& e) {
      raise(parameter_error, py::dict(), e.what());
    } catch (const NumericalError& e) {
      py::dict a;
      a["node"] = e.node;
      a["cycle"] = e.cycle;
      raise(numerical_error, a, e.what());
    }
  });
}

}  // namespace tsg::python
