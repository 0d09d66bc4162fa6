#include "result_arrays.hpp"

#include <algorithm>

namespace jointflow::python {

namespace {
template <typename T>
py::array_t<T> copy_of(const std::vector<T>& v) {
  py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}
}  // namespace

py::array_t<double> float_array(const std::vector<double>& v) { return copy_of(v); }
py::array_t<std::uint64_t> uint_array(const std::vector<std::uint64_t>& v) { return copy_of(v); }
py::array_t<std::int64_t> int_array(const std::vector<std::int64_t>& v) { return copy_of(v); }
py::array_t<std::uint8_t> byte_array(const std::vector<std::uint8_t>& v) { return copy_of(v); }

py::array_t<double> vec3_array(const std::vector<Vec3>& v) {
  py::array_t<double> a({static_cast<py::ssize_t>(v.size()), py::ssize_t{3}});
  double* p = a.mutable_data();
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int c = 0; c < 3; ++c) p[i * 3 + static_cast<std::size_t>(c)] = v[i][c];
  return a;
}

py::array_t<double> mat3_array(const Mat3& m) {
  py::array_t<double> a({py::ssize_t{3}, py::ssize_t{3}});
  double* p = a.mutable_data();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) p[r * 3 + c] = m(r, c);
  return a;
}

py::array str_array(const std::vector<std::string>& v) {
  py::list items;
  for (const std::string& s : v) items.append(py::str(s));
  return py::module_::import("numpy").attr("array")(items, py::arg("dtype") = "U");
}

}  // namespace jointflow::python
