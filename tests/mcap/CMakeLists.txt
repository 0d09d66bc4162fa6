# MCAP library tests: one executable per *_test.cpp, all linked against jointflow_mcap
# (and jointflow_recording for the Protobuf schema tests).
file(GLOB JF_MCAP_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${JF_MCAP_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE jointflow_mcap jointflow_recording GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE JOINTFLOW_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS mcap)
endforeach()
