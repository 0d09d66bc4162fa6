#pragma once
// Building the numpy arrays of a result from C++ vectors (always fresh, owned copies).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <string>
#include <vector>

#include "jointflow/types.hpp"

namespace jointflow::python {

namespace py = pybind11;

py::array_t<double> float_array(const std::vector<double>& v);
py::array_t<std::uint64_t> uint_array(const std::vector<std::uint64_t>& v);
py::array_t<std::int64_t> int_array(const std::vector<std::int64_t>& v);
py::array_t<std::uint8_t> byte_array(const std::vector<std::uint8_t>& v);
py::array_t<double> vec3_array(const std::vector<Vec3>& v);  // shape (N, 3)
py::array_t<double> mat3_array(const Mat3& m);                // shape (3, 3)
py::array str_array(const std::vector<std::string>& v);       // numpy str array (dtype <U)

}  // namespace jointflow::python
