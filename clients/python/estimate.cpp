#include "estimate.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string_view>

#include "array_input.hpp"
#include "result_arrays.hpp"

namespace jointflow::python {

namespace {

const char* const kZeroForm =
    " (expected None, a string 'T0:T1' or 'T0:T1=DEG', or a tuple (t0, t1) or (t0, t1, deg); "
    "times in s, deg in degrees)";

bool parse_finite(std::string_view s, double& v) {
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
  if (s.size() > 1 && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  return res.ec == std::errc() && res.ptr == s.data() + s.size() && std::isfinite(v);
}

double finite_number(const py::handle& h, const char* what) {
  if (!py::isinstance<py::float_>(h) && !py::isinstance<py::int_>(h) &&
      !py::hasattr(h, "__float__"))
    throw py::type_error(std::string("zero_at: ") + what + " is not a number" + kZeroForm);
  const double v = h.cast<double>();
  if (!std::isfinite(v))
    throw py::value_error(std::string("zero_at: ") + what + " is not finite" + kZeroForm);
  return v;
}

ZeroReference zero_reference(const py::object& z) {
  ZeroReference out;
  if (z.is_none()) return out;
  out.enabled = true;
  if (py::isinstance<py::str>(z)) {
    const std::string text = z.cast<std::string>();
    std::string_view s = text;
    std::string_view deg;
    if (const std::size_t eq = s.find('='); eq != std::string_view::npos) {
      deg = s.substr(eq + 1);
      s = s.substr(0, eq);
      if (deg.empty()) throw py::value_error("zero_at '" + text + "': missing DEG after '='" + kZeroForm);
    }
    const std::size_t colon = s.find(':');
    if (colon == std::string_view::npos)
      throw py::value_error("zero_at '" + text + "': missing ':' between T0 and T1" + kZeroForm);
    if (!parse_finite(s.substr(0, colon), out.t0))
      throw py::value_error("zero_at '" + text + "': T0 is not a finite number" + kZeroForm);
    if (!parse_finite(s.substr(colon + 1), out.t1))
      throw py::value_error("zero_at '" + text + "': T1 is not a finite number" + kZeroForm);
    if (!deg.empty() && !parse_finite(deg, out.angle_deg))
      throw py::value_error("zero_at '" + text + "': DEG is not a finite number" + kZeroForm);
  } else if (py::isinstance<py::tuple>(z) || py::isinstance<py::list>(z)) {
    const py::sequence seq = z;
    if (seq.size() != 2 && seq.size() != 3)
      throw py::value_error("zero_at: " + std::to_string(seq.size()) + " items" + kZeroForm);
    out.t0 = finite_number(seq[0], "t0");
    out.t1 = finite_number(seq[1], "t1");
    if (seq.size() == 3) out.angle_deg = finite_number(seq[2], "deg");
  } else {
    throw py::type_error("zero_at: got " + std::string(py::str(py::type::of(z))) + kZeroForm);
  }
  if (!(out.t0 < out.t1)) throw py::value_error("zero_at: t0 must be less than t1" + std::string(kZeroForm));
  return out;
}

int flexion_sign(const py::object& f) {
  if (f.is_none()) return 0;
  if (py::isinstance<py::str>(f)) {
    const std::string s = f.cast<std::string>();
    if (s == "auto") return 0;
    if (s == "+1" || s == "1") return 1;
    if (s == "-1") return -1;
    throw py::value_error("flexion_sign must be 'auto', +1 or -1 (got '" + s + "')");
  }
  if (py::isinstance<py::int_>(f) && !py::isinstance<py::bool_>(f)) {
    const long v = f.cast<long>();
    if (v == 0 || v == 1 || v == -1) return static_cast<int>(v);
  }
  throw py::value_error("flexion_sign must be 'auto', +1 or -1 (got " + std::string(py::repr(f)) + ")");
}

// Mirrors jointflow-offline's params_row_wanted(): scheduled windows plus actual slip refits
// (the fitter repeats status slip_refit on later check boundaries; the version tells a refit).
bool params_row_wanted(const ParamsUpdate& u, std::uint64_t previous_version) {
  return u.kind == BoundaryKind::Window ||
         (u.status == FitStatus::SlipRefit && u.version != previous_version);
}

py::dict params_table(const std::vector<ParamsUpdate>& rows) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::uint64_t> index, window_index, boundary_sample, first, last, version;
  std::vector<std::int64_t> slip;
  std::vector<double> t_begin, t_end, cost_j, cost_o, axis_info;
  std::vector<Vec3> j_t, j_s, o_t, o_s;
  std::vector<std::string> kind, status, note;
  const Vec3 nan3(nan, nan, nan);
  for (const ParamsUpdate& u : rows) {
    index.push_back(u.boundary_index);
    kind.emplace_back(u.kind == BoundaryKind::Window ? "window" : "slip_refit");
    window_index.push_back(u.window_index);
    boundary_sample.push_back(u.boundary_sample);
    t_begin.push_back(u.t_begin);
    t_end.push_back(u.t_end);
    first.push_back(u.fit_first_sample);
    last.push_back(u.fit_last_sample);
    j_t.push_back(u.has_params ? u.params.j_t : nan3);
    j_s.push_back(u.has_params ? u.params.j_s : nan3);
    o_t.push_back(u.has_params ? u.params.o_t : nan3);
    o_s.push_back(u.has_params ? u.params.o_s : nan3);
    cost_j.push_back(u.cost_j);
    cost_o.push_back(u.cost_o);
    axis_info.push_back(u.axis_info);
    status.emplace_back(to_string(u.status));
    version.push_back(u.version);
    slip.push_back(u.slip_sample);
    note.push_back(u.note);
  }
  py::dict d;
  d["index"] = uint_array(index);
  d["kind"] = str_array(kind);
  d["window_index"] = uint_array(window_index);
  d["boundary_sample"] = uint_array(boundary_sample);
  d["t_begin"] = float_array(t_begin);
  d["t_end"] = float_array(t_end);
  d["fit_first_sample"] = uint_array(first);
  d["fit_last_sample"] = uint_array(last);
  d["j_t"] = vec3_array(j_t);
  d["j_s"] = vec3_array(j_s);
  d["o_t"] = vec3_array(o_t);
  d["o_s"] = vec3_array(o_s);
  d["cost_j"] = float_array(cost_j);
  d["cost_o"] = float_array(cost_o);
  d["axis_info"] = float_array(axis_info);
  d["status"] = str_array(status);
  d["version"] = uint_array(version);
  d["slip_sample"] = int_array(slip);
  d["note"] = py::cast(note);
  return d;
}

}  // namespace

PipelineParams pipeline_params(const EstimateOptions& opt) {
  // The same translation as jointflow-offline's build_params (clients/offline/offline_options.cpp);
  // tests/python/test_estimate.py checks the results are identical with non-default options.
  if (opt.window != 0 && opt.window < 10)
    throw py::value_error("window must be >= 10 samples, or 0 for window_s (got " + std::to_string(opt.window) +
                          "; the paper uses 500, below 100 the fit is poor)");
  if (opt.window == 0 && !(opt.window_s >= 0.1 && opt.window_s <= 120.0))
    throw py::value_error("window_s must be in [0.1, 120] s (got " + std::to_string(opt.window_s) + ")");
  if (opt.order < 1) throw py::value_error("order must be >= 1 (got " + std::to_string(opt.order) + ")");
  if (opt.hop < 0)
    throw py::value_error("hop must be >= 0 (got " + std::to_string(opt.hop) + "; 0 means one window)");
  PipelineParams p;
  FitterParams& f = p.fitter;
  f.window = opt.window;
  f.window_s = opt.window_s;
  f.order = opt.order;
  f.hop = opt.hop;
  f.flexion_sign = flexion_sign(opt.flexion_sign);
  const ZeroReference z = zero_reference(opt.zero_at);
  if (z.enabled) p.zero.at = z;
  // As jointflow-offline: the history is derived from the window (core fit_history_to_window;
  // the module has no history option, so nothing can be refused).
  if (Status s = fit_history_to_window(p, false); !s) throw py::value_error("history: " + s.message());
  if (!std::isfinite(opt.acc_smoothing))
    throw py::value_error("acc_smoothing must be finite (seconds)");
  p.fusion.acc_smoothing_s = opt.acc_smoothing;
  if (Status s = validate(p.fusion); !s) throw py::value_error("acc_smoothing: " + s.message());
  if (Status s = validate(f); !s) throw py::value_error("invalid parameters: " + s.message());
  if (Status s = validate(p.zero); !s) throw py::value_error("zero_at: " + s.message());
  return p;
}

py::dict estimate(const py::handle& t, const py::handle& gyr_t, const py::handle& acc_t,
                  const py::handle& gyr_s, const py::handle& acc_s, const EstimateOptions& opt) {
  const PipelineParams params = pipeline_params(opt);
  const std::vector<ImuPairSample> samples = samples_from_arrays(t, gyr_t, acc_t, gyr_s, acc_s);
  const ZeroReference& z = params.zero.at;
  if (z.enabled && (z.t1 < samples.front().t || z.t0 > samples.back().t)) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "zero_at %.6g:%.6g lies outside the recording (t = %.6g .. %.6g s)",
                  z.t0, z.t1, samples.front().t, samples.back().t);
    throw py::value_error(buf);
  }

  const std::size_t n = samples.size();
  std::vector<double> out_t, angle, angle_gyro, angle_acc, sigma;
  std::vector<std::uint64_t> version;
  std::vector<std::uint8_t> status_code;
  for (auto* v : {&out_t, &angle, &angle_gyro, &angle_acc, &sigma}) v->reserve(n);
  version.reserve(n);
  status_code.reserve(n);
  std::vector<ParamsUpdate> rows;
  std::uint64_t expected_index = 0;
  bool order_broken = false;
  {
    py::gil_scoped_release unlocked;  // pure C++ from here: other Python threads may run
    std::uint64_t last_version = 0;
    auto on_angle = [&](const AngleOutput& a) {
      if (a.index != expected_index) order_broken = true;
      ++expected_index;
      out_t.push_back(a.t);
      angle.push_back(io::rad_to_deg(a.angle));
      angle_gyro.push_back(io::rad_to_deg(a.angle_gyro));
      angle_acc.push_back(io::rad_to_deg(a.angle_acc));
      sigma.push_back(io::rad_to_deg(a.sigma));
      version.push_back(a.params_version);
      status_code.push_back(static_cast<std::uint8_t>(a.status));
    };
    auto on_params = [&](const ParamsUpdate& u) {
      if (params_row_wanted(u, last_version)) rows.push_back(u);
      last_version = u.version;
    };
    Pipeline pipeline(params, on_angle, on_params);
    for (const ImuPairSample& s : samples) pipeline.push(s);
    pipeline.finish();
  }
  if (order_broken || out_t.size() != n)
    throw std::runtime_error("internal error: the pipeline produced " + std::to_string(out_t.size()) +
                             " angles for " + std::to_string(n) + " samples");

  std::vector<std::string> status;
  status.reserve(n);
  for (std::uint8_t c : status_code) status.emplace_back(to_string(static_cast<AngleStatus>(c)));
  py::dict d;
  d["t"] = float_array(out_t);
  d["angle_deg"] = float_array(angle);
  d["angle_gyro_deg"] = float_array(angle_gyro);
  d["angle_acc_deg"] = float_array(angle_acc);
  d["sigma_deg"] = float_array(sigma);
  d["params_version"] = uint_array(version);
  d["status"] = str_array(status);
  d["status_code"] = byte_array(status_code);
  d["params"] = params_table(rows);
  return d;
}

py::dict read_csv(const std::string& path, const std::string& gyro_unit,
                  const std::string& acc_unit, bool repair, bool check_units) {
  io::CsvReadOptions o;
  if (!io::parse_gyro_unit(gyro_unit, o.gyro_unit))
    throw py::value_error("gyro_unit must be 'rad/s' or 'deg/s' (got '" + gyro_unit + "')");
  if (!io::parse_acc_unit(acc_unit, o.acc_unit))
    throw py::value_error("acc_unit must be 'm/s2' or 'g' (got '" + acc_unit + "')");
  o.repair = repair;
  o.check_units = check_units;
  Result<io::InterchangeRecording> rec = [&] {
    py::gil_scoped_release unlocked;
    return io::read_interchange_csv(path, o);
  }();
  if (!rec) {
    const StatusCode c = rec.status().code();
    if (c == StatusCode::NotFound) {
      PyErr_SetString(PyExc_FileNotFoundError, rec.status().message().c_str());
      throw py::error_already_set();
    }
    if (c == StatusCode::IoError) {
      PyErr_SetString(PyExc_OSError, rec.status().message().c_str());
      throw py::error_already_set();
    }
    throw py::value_error(rec.status().message());
  }
  std::vector<double> t;
  std::vector<Vec3> gt, at, gs, as;
  for (const ImuPairSample& s : rec->samples) {
    t.push_back(s.t);
    gt.push_back(s.gyr_t);
    at.push_back(s.acc_t);
    gs.push_back(s.gyr_s);
    as.push_back(s.acc_s);
  }
  py::dict d;
  d["t"] = float_array(t);
  d["gyr_t"] = vec3_array(gt);
  d["acc_t"] = vec3_array(at);
  d["gyr_s"] = vec3_array(gs);
  d["acc_s"] = vec3_array(as);
  if (rec->has_ref) d["ref_deg"] = float_array(rec->ref_deg);
  d["warnings"] = py::cast(rec->warnings);
  d["repaired_values"] = rec->repaired_values;
  d["time_gaps"] = rec->time_gaps;
  return d;
}

}  // namespace jointflow::python
