#pragma once
// jointflow.estimate(): the core's Pipeline over numpy arrays, exactly as jointflow-offline
// runs it over a CSV (same parameter translation, same order of pushes, same row selection for
// the parameter table), so that the two give bit-identical numbers.
#include <pybind11/pybind11.h>

#include "jointflow/io/interchange_csv.hpp"
#include "jointflow/pipeline.hpp"

namespace jointflow::python {

namespace py = pybind11;

// The keyword arguments of estimate(), with jointflow-offline's defaults and meanings.
struct EstimateOptions {
  int window = 0;                // samples per fitting window s_w (--window), >= 10; 0 = window_s
  double window_s = 5.0;         // s, the window when `window` is 0 (--window-s), at the data's rate
  int order = 6;                 // EKF iterations per window (--order), >= 1
  int hop = 0;                   // samples between scheduled fits (--hop); 0 = window
  double acc_smoothing = 0.3;    // s (--acc-smoothing); 0 = single samples
  py::object zero_at;            // None, "T0:T1[=DEG]", (t0, t1) or (t0, t1, deg); s, s, deg
  py::object flexion_sign;       // "auto" (or None/0), +1 or -1 (--flexion-sign)
};

// Validates the options (ValueError/TypeError naming the keyword) into pipeline parameters.
PipelineParams pipeline_params(const EstimateOptions& opt);

// Runs the pipeline; returns the result dict documented in module.cpp.
py::dict estimate(const py::handle& t, const py::handle& gyr_t, const py::handle& acc_t,
                  const py::handle& gyr_s, const py::handle& acc_s, const EstimateOptions& opt);

// jointflow.read_csv(): the interchange CSV through the core's reader (the CLI's unit
// conversion, checks and repair), as a dict of arrays that estimate() takes.
py::dict read_csv(const std::string& path, const std::string& gyro_unit,
                  const std::string& acc_unit, bool repair, bool check_units);

}  // namespace jointflow::python
