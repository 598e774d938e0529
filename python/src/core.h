#pragma once
// The backsub._core extension: a parsed scenario with its const model (System), simulation
// histories whose arrays are views of C++ buffers (History), and the registry as data.

#include <pybind11/pybind11.h>

namespace backsub::python {
namespace py = pybind11;

void bindRegistry(py::module_& m);
void bindSystem(py::module_& m);

}  // namespace backsub::python
