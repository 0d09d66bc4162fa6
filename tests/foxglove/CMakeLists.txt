# jointflow-foxglove against the reference Foxglove WebSocket client (@foxglove/ws-protocol, npm;
# packages go to the build tree, versions locked in package-lock.json). Label "foxglove";
# skipped (exit 77) only when the npm registry cannot be reached.
if(NOT TARGET jointflow-foxglove)
  return()
endif()
# The protocol pieces and the queue, without sockets or DDS.
add_executable(foxglove_ws_test ws_messages_test.cpp)
target_link_libraries(foxglove_ws_test PRIVATE jointflow_foxglove_ws GTest::gtest GTest::gtest_main)
gtest_discover_tests(foxglove_ws_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "foxglove;unit")
find_program(NODE_EXECUTABLE node)
find_program(NPM_EXECUTABLE npm)
if(NOT NODE_EXECUTABLE OR NOT NPM_EXECUTABLE)
  message(STATUS "tests/foxglove: node or npm not found, Foxglove bridge test not registered")
  return()
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME foxglove.lockstep_angles_equal_fusion
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/foxglove_it.py ${CMAKE_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR}/foxglove-deps)
set_tests_properties(foxglove.lockstep_angles_equal_fusion PROPERTIES
  LABELS "foxglove;integration" SKIP_RETURN_CODE 77 TIMEOUT 600
  ENVIRONMENT "JF_BIN_DIR=${CMAKE_BINARY_DIR}/bin;JF_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
