# Multi-process tests: the real executables on loopback, one DDS domain per test (41-51).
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

# Hostile input (issue 9, section 1): one file per feature, domains 100-109.
foreach(t udp limits_config)
  add_test(NAME integration.hostile_${t}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_hostile_input.py ${t})
  set_tests_properties(integration.hostile_${t} PROPERTIES
    LABELS integration TIMEOUT 180 RUN_SERIAL TRUE SKIP_RETURN_CODE 77
    ENVIRONMENT "JF_BIN_DIR=${CMAKE_BINARY_DIR}/bin;JF_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
endforeach()
