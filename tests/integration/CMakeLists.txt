# Multi-process tests: the real executables on loopback, one DDS domain per test (41-51, 130-149).
# two_nodes runs them on two network namespaces joined by a veth pair; it needs root and iproute2
# and exits 77 (skipped) without them; security needs openssl and root (it captures loopback).
if(NOT JOINTFLOW_BUILD_DDS)
  return()
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(JF_IT_TESTS lockstep_recording lockstep_simulated two_joints_shared_sensor fitter_killed
                late_fusion udp_emulator bad_input fast_replay_shutdown live_best_effort two_nodes
                security)
foreach(t ${JF_IT_TESTS})
  add_test(NAME integration.${t}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/jointflow_it.py ${t})
  set_tests_properties(integration.${t} PROPERTIES
    LABELS integration
    TIMEOUT 180
    # Each test owns its domain; these can run in parallel but share 2 cores, keep them serial.
    RUN_SERIAL TRUE
    SKIP_RETURN_CODE 77
    ENVIRONMENT "JF_BIN_DIR=${CMAKE_BINARY_DIR}/bin;JF_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
endforeach()

# One file per feature (issue 9): <file>.py <test>, each test on its own domain (see the file).
set(JF_IT_FEATURE_TESTS
    "test_clean_stop:pipeline_timeout" "test_clean_stop:double_signal"
    "test_launcher_failures:gateway_fails" "test_launcher_failures:usage_exit_codes"
    "test_live_adoption:fitter_stopped" "test_live_adoption:gateway_and_fitter_restart"
    "test_failover:kill_primary"
    "zero_it:lockstep_zero_warm" "zero_it:live_sim_standing"
    "test_fleets:two_systems" "test_fleets:duplicate_publisher"
    "test_lossy_links:lossy_lockstep" "test_lossy_links:lossy_best_effort"
    "test_discovery_server:discovery_server" "test_systemd_units:systemd_units"
    "test_sensor_lost:sensor_lost" "test_sensor_lost:udp_ids_ready")
foreach(entry ${JF_IT_FEATURE_TESTS})
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 file)
  list(GET parts 1 t)
  add_test(NAME integration.${t}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/${file}.py ${t})
  set_tests_properties(integration.${t} PROPERTIES
    LABELS integration
    TIMEOUT 240
    RUN_SERIAL TRUE
    SKIP_RETURN_CODE 77
    ENVIRONMENT "JF_BIN_DIR=${CMAKE_BINARY_DIR}/bin;JF_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
endforeach()

# Hostile input (issue 9, section 1): one file per feature, domains 100-109.
foreach(t udp limits_config)
  add_test(NAME integration.hostile_${t}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_hostile_input.py ${t})
  set_tests_properties(integration.hostile_${t} PROPERTIES
    LABELS integration TIMEOUT 180 RUN_SERIAL TRUE SKIP_RETURN_CODE 77
    ENVIRONMENT "JF_BIN_DIR=${CMAKE_BINARY_DIR}/bin;JF_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
endforeach()
