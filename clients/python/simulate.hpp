#pragma once
// jointflow.simulate(): the core's knee simulator (jointflow::sim::simulate, as jointflow-sim
// runs it), configured by keyword arguments named exactly like the SimParams fields
// (core/include/jointflow/sim/sim_params.hpp, where units and defaults are documented).
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

namespace jointflow::python {

namespace py = pybind11;

py::dict simulate(const py::kwargs& kwargs);

// The keyword names simulate() accepts, for its docstring and error messages.
std::vector<std::string> simulate_keywords();

}  // namespace jointflow::python
