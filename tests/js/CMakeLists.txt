# Independent reader test: a recording written by our C++ code is read with the reference MCAP
# library for TypeScript (@mcap/core) and decoded with protobufjs. Needs Node.js and, the first
# time, the npm registry (packages go to the build tree; the test is skipped, exit 77, only when
# the registry cannot be reached).
find_program(NODE_EXECUTABLE node)
find_program(NPM_EXECUTABLE npm)
if(NOT NODE_EXECUTABLE OR NOT NPM_EXECUTABLE)
  message(STATUS "tests/js: node or npm not found, independent MCAP reader test not registered")
  return()
endif()
add_executable(make_js_recording make_js_recording.cpp)
target_link_libraries(make_js_recording PRIVATE jointflow_recording)
target_compile_options(make_js_recording PRIVATE ${JOINTFLOW_WARNINGS})
add_test(NAME js_mcap_reference_reader
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_js_test.sh ${CMAKE_CURRENT_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR}/js-deps $<TARGET_FILE:make_js_recording> ${CMAKE_CURRENT_BINARY_DIR}/work
                 $<TARGET_FILE:jointflow-record>)
set_tests_properties(js_mcap_reference_reader PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS "js;mcap")
