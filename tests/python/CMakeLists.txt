# Tests of the `jointflow` Python module (clients/python), label "python": bit-for-bit equality
# with jointflow-offline and jointflow-sim, accuracy on simulated gait, hostile input.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
foreach(name estimate_equals_offline simulate hostile_input)
  add_test(NAME python.${name}
           COMMAND ${Python3_EXECUTABLE} -m unittest -v test_${name}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python.${name} PROPERTIES
    LABELS python TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;JOINTFLOW_BIN_DIR=${CMAKE_BINARY_DIR}/bin;JOINTFLOW_DATA_DIR=${JOINTFLOW_DATA_DIR};JOINTFLOW_TEST_WORK=${CMAKE_CURRENT_BINARY_DIR}/work-${name}")
endforeach()

# Building the tests builds what they run.
function(jointflow_python_test_depends)
  if(TARGET jointflow_python AND TARGET jointflow-offline AND TARGET jointflow-sim)
    add_custom_target(python_test_deps ALL DEPENDS jointflow_python jointflow-offline jointflow-sim)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL jointflow_python_test_depends)
