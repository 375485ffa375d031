// tensegrity._core: the engine for Python (docs/python.md); the package tensegrity
// (tensegrity/__init__.py) adds the scene builder and result objects on top.
#include "python/bindings.h"

PYBIND11_MODULE(_core, m) {
  m.doc() = "Tensegrity's engine: scenes, simulations, the mechanics lab, molecules and hands.";
  tsg::python::bind_errors(m);
  tsg::python::bind_parameters(m);
  tsg::python::bind_simulation(m);
  tsg::python::bind_lab(m);
}
