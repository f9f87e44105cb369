#pragma once
// The pieces of the Python module `ilgap._ilgap`, one job per file, and the
// conversions they share.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <optional>

#include "ilgap/occupancy.hpp"

namespace ilgap::python {

namespace py = pybind11;

void bind_instances(py::module_& m);  // instances.cpp
void bind_data(py::module_& m);       // data.cpp
void bind_solve(py::module_& m);      // solve.cpp
void bind_sweep(py::module_& m);      // sweep.cpp
void bind_bounds(py::module_& m);     // bounds.cpp

// An (H, S, A) float64 array holding a copy of `tables`.
py::array_t<double> to_array(const StepMatrices& tables);

// A value, or None.
inline py::object optional_value(const std::optional<double>& value) {
  return value ? py::object(py::float_(*value)) : py::object(py::none());
}

}  // namespace ilgap::python
