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

# Tools for the DDS round trip and the measurement (docs/RECORDING.md).
add_executable(make_imu_recording tools/make_imu_recording.cpp)
target_link_libraries(make_imu_recording PRIVATE jointflow_recording)
add_executable(mcap_payload_diff tools/mcap_payload_diff.cpp)
target_link_libraries(mcap_payload_diff PRIVATE jointflow_mcap)

# The DDS round trip (record -> replay -> record, bit-identical; SIGKILL + recover) needs both
# DDS programs.
if(TARGET jointflow-record AND TARGET jointflow-replay)
  add_test(NAME mcap_record_replay_roundtrip
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/record_replay_roundtrip.sh ${CMAKE_BINARY_DIR}/bin
                   ${CMAKE_CURRENT_BINARY_DIR}/roundtrip 87)
  set_tests_properties(mcap_record_replay_roundtrip PROPERTIES TIMEOUT 180 LABELS "mcap;dds" RUN_SERIAL TRUE)
endif()

# Lockstep replay equals jointflow-offline on the exported CSV (needs the three services).
if(TARGET jointflow-record AND TARGET jointflow-replay AND TARGET jointflow-gateway AND TARGET jointflow-fitter
   AND TARGET jointflow-fusion AND TARGET jointflow-offline)
  add_test(NAME mcap_lockstep_replay_equals_offline
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lockstep_replay_offline.sh ${CMAKE_BINARY_DIR}/bin
                   ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/lockstep 89)
  set_tests_properties(mcap_lockstep_replay_equals_offline PROPERTIES TIMEOUT 600 LABELS "mcap;dds" RUN_SERIAL TRUE)
  # The same with the per-reading layouts: a recording as the services made it before ImuFrames
  # and AngleFrames (one ImuSample per reading, one JointAngle per angle).
  add_test(NAME mcap_lockstep_replay_equals_offline_per_reading
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lockstep_replay_offline.sh ${CMAKE_BINARY_DIR}/bin
                   ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/lockstep_per_reading 210 IMU_LAYOUT_PER_READING
                   ANGLE_LAYOUT_PER_SAMPLE)
  set_tests_properties(mcap_lockstep_replay_equals_offline_per_reading PROPERTIES TIMEOUT 600 LABELS "mcap;dds"
                       RUN_SERIAL TRUE)
endif()

# export --params of a lockstep recording equals jointflow-offline --params-out and feeds
# jointflow-eval plot --params (issue 11, 5; DDS domain 218).
if(TARGET jointflow-record AND TARGET jointflow-gateway AND TARGET jointflow-fitter AND TARGET jointflow-fusion
   AND TARGET jointflow-offline AND TARGET jointflow-eval)
  add_test(NAME mcap_export_params_plot
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/export_params_plot.sh ${CMAKE_BINARY_DIR}/bin
                   ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/export_params 218)
  set_tests_properties(mcap_export_params_plot PROPERTIES TIMEOUT 300 LABELS "mcap;dds" RUN_SERIAL TRUE)
endif()
