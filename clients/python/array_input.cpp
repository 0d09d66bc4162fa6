#include "array_input.hpp"

#include <cmath>
#include <cstdio>

namespace jointflow::python {

namespace {

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) {
    if (i > 0) s += ", ";
    s += std::to_string(a.shape(i));
  }
  if (a.ndim() == 1) s += ",";
  return s + ")";
}

std::string value_text(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

py::array_t<double, py::array::c_style> as_float_array(const py::handle& obj, const char* name) {
  if (obj.is_none()) throw py::type_error(std::string(name) + " is None; expected a numeric array");
  // First without conversion, to look at the dtype: numpy would otherwise turn "1.5" strings into
  // numbers and drop the imaginary part of complex values with only a warning.
  py::array raw = py::array::ensure(obj);
  if (!raw) {
    PyErr_Clear();
    throw py::type_error(std::string(name) + ": cannot be read as an array (got " +
                         std::string(py::str(py::type::of(obj))) + ")");
  }
  const char kind = raw.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw py::type_error(std::string(name) + ": expected real numbers, got an array of dtype " +
                         std::string(py::str(raw.dtype())));
  return py::array_t<double, py::array::c_style>(raw);  // copies/casts only when needed
}

std::vector<ImuPairSample> samples_from_arrays(const py::handle& t_obj, const py::handle& gyr_t,
                                               const py::handle& acc_t, const py::handle& gyr_s,
                                               const py::handle& acc_s) {
  const auto t = as_float_array(t_obj, "t");
  if (t.ndim() != 1)
    throw py::value_error("t: expected shape (N,), got " + shape_text(t));
  const py::ssize_t n = t.shape(0);
  if (n < 1) throw py::value_error("t: no samples (N = 0)");

  struct Named {
    const char* name;
    py::array_t<double, py::array::c_style> a;
  };
  Named vecs[4] = {{"gyr_t", as_float_array(gyr_t, "gyr_t")},
                   {"acc_t", as_float_array(acc_t, "acc_t")},
                   {"gyr_s", as_float_array(gyr_s, "gyr_s")},
                   {"acc_s", as_float_array(acc_s, "acc_s")}};
  for (const Named& v : vecs) {
    if (v.a.ndim() != 2 || v.a.shape(1) != 3)
      throw py::value_error(std::string(v.name) + ": expected shape (N, 3) with N = len(t) = " +
                            std::to_string(n) + ", got " + shape_text(v.a));
    if (v.a.shape(0) != n)
      throw py::value_error(std::string(v.name) + ": has " + std::to_string(v.a.shape(0)) +
                            " rows but t has " + std::to_string(n) + " (lengths must match)");
  }

  const double* tp = t.data();
  for (py::ssize_t i = 0; i < n; ++i) {
    if (!std::isfinite(tp[i]))
      throw py::value_error("t[" + std::to_string(i) + "] is " + value_text(tp[i]) +
                            "; every time must be finite (seconds)");
    if (i > 0 && !(tp[i] > tp[i - 1]))
      throw py::value_error("t[" + std::to_string(i) + "] = " + value_text(tp[i]) +
                            " is not after t[" + std::to_string(i - 1) + "] = " +
                            value_text(tp[i - 1]) + "; t must be strictly increasing (seconds)");
  }
  std::vector<ImuPairSample> out(static_cast<std::size_t>(n));
  Vec3 ImuPairSample::*fields[4] = {&ImuPairSample::gyr_t, &ImuPairSample::acc_t,
                                    &ImuPairSample::gyr_s, &ImuPairSample::acc_s};
  for (int k = 0; k < 4; ++k) {
    const double* p = vecs[k].a.data();
    for (py::ssize_t i = 0; i < n; ++i) {
      for (int c = 0; c < 3; ++c) {
        const double v = p[i * 3 + c];
        if (!std::isfinite(v))
          throw py::value_error(std::string(vecs[k].name) + "[" + std::to_string(i) + ", " +
                                std::to_string(c) + "] is " + value_text(v) +
                                "; sensor values must be finite (repair or drop missing samples "
                                "first; jointflow.read_csv repairs short gaps as the CLI does)");
        (out[static_cast<std::size_t>(i)].*fields[k])[c] = v;
      }
    }
  }
  for (py::ssize_t i = 0; i < n; ++i) out[static_cast<std::size_t>(i)].t = tp[i];
  return out;
}

}  // namespace jointflow::python
