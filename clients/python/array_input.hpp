#pragma once
// Checking what Python hands us: every array is hostile until its shape, dtype and values are
// known. Failures raise Python exceptions (TypeError for a wrong type, ValueError for a wrong
// shape or value) whose message names the argument, and the row and column of a bad value.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "jointflow/types.hpp"

namespace jointflow::python {

namespace py = pybind11;

// A C-contiguous float64 copy of `obj` (any real-number array-like: list, int or float array).
// Raises TypeError for non-numeric data (strings, objects, complex, bool).
py::array_t<double, py::array::c_style> as_float_array(const py::handle& obj, const char* name);

// The five estimate() inputs as paired samples: t shape (N,), the others (N, 3); N >= 1;
// every value finite; t strictly increasing.
std::vector<ImuPairSample> samples_from_arrays(const py::handle& t, const py::handle& gyr_t,
                                               const py::handle& acc_t, const py::handle& gyr_s,
                                               const py::handle& acc_s);

}  // namespace jointflow::python
