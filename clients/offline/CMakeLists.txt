# jointflow-offline: run the online pipeline over an interchange CSV, sample by sample.
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)

add_executable(jointflow-offline
  main.cpp
  offline_options.cpp
  zero_spec.cpp
  csv_output.cpp
  progress.cpp
  run_summary.cpp
  reference_check.cpp
  mot_output.cpp)
target_include_directories(jointflow-offline PRIVATE ${CLI11_INCLUDE_DIR})
target_link_libraries(jointflow-offline PRIVATE jointflow_core)
target_compile_options(jointflow-offline PRIVATE ${JOINTFLOW_WARNINGS})

# The CLI test (tests/unit/offline_cli_test.cpp) runs this binary, so building the test must
# build it too. The test target is defined later (tests/ comes after clients/), hence deferred
# to the end of the top-level directory.
function(jointflow_offline_test_depends)
  if(TARGET offline_cli_test)
    add_dependencies(offline_cli_test jointflow-offline)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL jointflow_offline_test_depends)
