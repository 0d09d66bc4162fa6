find_package(GTest REQUIRED)
include(GoogleTest)

# Every tests/unit/*_test.cpp is its own executable so parts can be written independently.
file(GLOB JOINTFLOW_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*_test.cpp)
# These need the generated DDS types: built only with DDS (below).
set(JOINTFLOW_DDS_UNIT_TESTS imu_frame_codec_test angle_frame_codec_test convert_test consumer_gate_test
    live_heartbeat_test)
list(FILTER JOINTFLOW_UNIT_TESTS EXCLUDE REGEX
     "(imu_frame_codec_test|angle_frame_codec_test|convert_test|consumer_gate_test|live_heartbeat_test)")
if(TARGET jointflow_svc_dds)
  foreach(name ${JOINTFLOW_DDS_UNIT_TESTS})
    list(APPEND JOINTFLOW_UNIT_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${name}.cpp)
  endforeach()
endif()
foreach(src ${JOINTFLOW_UNIT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE jointflow_core GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE JOINTFLOW_DATA_DIR="${JOINTFLOW_DATA_DIR}"
                                             JOINTFLOW_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endforeach()

# Tests that start executables (CLI tests, multi-process DDS tests) live in their own folders.
foreach(sub cli integration browser js mcap python foxglove fuzz formats)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()

# DDS-free parts of services/common: waits, replay pacing (header-only), the history rule of the
# config loader and the choice of free shared-memory ports.
foreach(name deadline_test replay_pacer_test history_rule_test shm_ports_test)
  if(TARGET ${name} AND TARGET jointflow_svc_base)
    target_link_libraries(${name} PRIVATE jointflow_svc_base)
  endif()
endforeach()
# Config tests need the services' loader (no DDS in it).
foreach(name config_ranges_test config_structure_test)
  if(TARGET ${name} AND TARGET jointflow_svc_base)
    target_link_libraries(${name} PRIVATE jointflow_svc_base)
  endif()
endforeach()

foreach(name ${JOINTFLOW_DDS_UNIT_TESTS})
  if(TARGET ${name})
    target_link_libraries(${name} PRIVATE jointflow_svc_dds)
  endif()
endforeach()
# The fusion's per-joint state (DDS-free part of services/fusion).
if(TARGET fusion_output_origins_test)
  if(TARGET jointflow_svc_base)
    target_sources(fusion_output_origins_test PRIVATE ${CMAKE_SOURCE_DIR}/services/fusion/joint_fusion_state.cpp)
    target_include_directories(fusion_output_origins_test PRIVATE ${CMAKE_SOURCE_DIR}/services/fusion)
    target_link_libraries(fusion_output_origins_test PRIVATE jointflow_svc_base)
  endif()
endif()
# The gateway's UDP decoder and readiness gate (DDS-free parts of services/gateway).
if(TARGET gateway_udp_input_test)
  if(TARGET jointflow_svc_base)
    target_sources(gateway_udp_input_test PRIVATE ${CMAKE_SOURCE_DIR}/services/gateway/udp_input.cpp
                                                  ${CMAKE_SOURCE_DIR}/services/gateway/sensor_stream.cpp)
    target_include_directories(gateway_udp_input_test PRIVATE ${CMAKE_SOURCE_DIR}/services/gateway)
    target_link_libraries(gateway_udp_input_test PRIVATE jointflow_svc_base)
  endif()
endif()
