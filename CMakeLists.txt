cmake_minimum_required(VERSION 3.22)
project(jointflow VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the estimator is numeric and the benchmarks must measure optimised code.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(JOINTFLOW_BUILD_TESTS "Build the tests" ON)
option(JOINTFLOW_BUILD_BENCH "Build the benchmarks" ON)
option(JOINTFLOW_BUILD_DDS "Build the Fast DDS services and clients" ON)

# Warnings for our own code only (generated code and third-party headers are not ours to fix).
set(JOINTFLOW_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

enable_testing()
set(JOINTFLOW_DATA_DIR ${CMAKE_SOURCE_DIR}/data CACHE PATH "Bundled recordings")

# Dependency order: the core (no middleware), the generated types, then what is built on them.
foreach(part core idl services clients tests bench)
  add_subdirectory(${part})
endforeach()
