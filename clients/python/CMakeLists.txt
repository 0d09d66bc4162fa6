# The `jointflow` Python module (pybind11): the core's Pipeline and simulator on numpy arrays.
# It lands in build/python/ (one extension module, no package): PYTHONPATH=build/python.
# Debian's interpreter is the one scripts/setup.sh installs numpy for: prefer it to a pyenv or venv
# python3 earlier on PATH (another one: -DPython3_EXECUTABLE=..., with numpy installed in it).
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Interpreter the jointflow module is built for")
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)  # Debian: pybind11-dev (scripts/setup.sh)

pybind11_add_module(jointflow_python MODULE
  module.cpp
  array_input.cpp
  estimate.cpp
  simulate.cpp
  result_arrays.cpp)
set_target_properties(jointflow_python PROPERTIES
  OUTPUT_NAME jointflow
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(jointflow_python PRIVATE jointflow_core)
target_compile_options(jointflow_python PRIVATE ${JOINTFLOW_WARNINGS})
