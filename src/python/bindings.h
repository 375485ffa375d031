// The parts of the Python module `tensegrity._core` (module.cpp calls each once).
#pragma once

#include <pybind11/pybind11.h>

namespace tsg::python {

namespace py = pybind11;

void bind_errors(py::module_& m);      // errors.cpp: the exception types and their translation
void bind_parameters(py::module_& m);  // parameters.cpp: the parameter tables
void bind_simulation(py::module_& m);  // simulation.cpp: scenes, simulations, snapshots, writers
void bind_lab(py::module_& m);         // lab.cpp: the mechanics lab, molecules, hands

}  // namespace tsg::python
