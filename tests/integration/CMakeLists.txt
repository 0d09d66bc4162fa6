# Multi-process tests: the real executables on loopback, one DDS domain per test (see each file).
# two_nodes runs them on two network namespaces joined by a veth pair; it needs root and iproute2
# and exits 77 (skipped) without them; security and shm_data_path need root (they capture loopback).
#
# Each test runs once per transport (issue 12), as Fast DDS' blackbox tests do:
#   integration.X      JF_IT_TRANSPORT=udp  profile jointflow_localhost_udp: everything over UDP 127.0.0.1
#   integration.X.shm  JF_IT_TRANSPORT=shm  profile jointflow_localhost: data over shared memory
# The shm variant uses another DDS domain (tests/integration/harness.py, transport_domain), so both
# may run at once. Labels: integration plus integration-udp or integration-shm
# (ctest -L integration-shm). Tests whose transport is fixed by the test itself run once.
if(NOT JOINTFLOW_BUILD_DDS)
  return()
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter)

# jf_integration_test(<ctest name> <file.py> <test> <timeout s> ONCE|BOTH)
function(jf_integration_test name file test timeout variants)
  set(transports udp)
  if(variants STREQUAL "BOTH")
    list(APPEND transports shm)
  endif()
  foreach(tr ${transports})
    set(n integration.${name})
    if(tr STREQUAL "shm")
      set(n integration.${name}.shm)
    endif()
    add_test(NAME ${n} COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/${file}.py ${test})
    set_tests_properties(${n} PROPERTIES
      LABELS "integration;integration-${tr}"
      TIMEOUT ${timeout}
      # Each test owns its domain; these could run in parallel but share 2 cores: keep them serial.
      RUN_SERIAL TRUE
      SKIP_RETURN_CODE 77
      ENVIRONMENT "JF_BIN_DIR=${CMAKE_BINARY_DIR}/bin;JF_SOURCE_DIR=${CMAKE_SOURCE_DIR};JF_IT_TRANSPORT=${tr}")
  endforeach()
endfunction()

# ONCE: no DDS data path (bad_input), or the test fixes the transport itself: two_nodes (two
# namespaces, UDP between them), lossy_* (JOINTFLOW_TEST_UDP_LOSS_PERCENT replaces every transport
# by a lossy UDP one), discovery_server (its own node profiles), shm_data_path (runs both
# profiles itself).
#
# A process restarted after a SIGKILL on the same host (issue 12): fitter_killed.shm and
# gateway_and_fitter_restart.shm failed once each on 2026-12-16 (the restarted fitter received no
# IMU sample within 30 s; the angles never went stale). Cause, reproduced for the fitter: the
# restarted process got the dead one's shared-memory port number, and a writer kept pushing into
# the dead port (Fast DDS 2.9; docs/ARCHITECTURE.md, "Shared memory after a SIGKILL").
# fitter_killed_repeatedly (8 restarts at 4 x 500 Hz) shows it: 3 of 3 .shm runs failed without
# the fix (services/common/src/shm_ports.cpp), 10 of 10 passed with it. With the fix, under
# /work/iso on the 2-core machine (load ~5): fitter_killed.shm 10/10, gateway_and_fitter_restart.shm
# 10/10. All three run on both transports.
foreach(entry
    "test_lockstep:lockstep_recording:BOTH" "test_lockstep:lockstep_simulated:BOTH"
    "test_lockstep:lockstep_batch_ticks:BOTH"
    # lockstep_per_reading: the layout, not the transport, is under test.
    "test_lockstep:lockstep_per_reading:ONCE"
    "test_shared_sensor:two_joints_shared_sensor:BOTH" "test_late_join:late_fusion:BOTH"
    "test_udp_emulator:udp_emulator:BOTH" "test_replay_shutdown:fast_replay_shutdown:BOTH"
    "test_best_effort:live_best_effort:BOTH" "test_security:security:BOTH"
    "test_bad_config:bad_input:ONCE" "test_two_nodes:two_nodes:ONCE" "test_fitter_restart:fitter_killed:BOTH"
    "test_fitter_restart:fitter_killed_repeatedly:BOTH")
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 file)
  list(GET parts 1 t)
  list(GET parts 2 variants)
  jf_integration_test(${t} ${file} ${t} 180 ${variants})
endforeach()

# <file>:<test>:<variants>, each test on its own domain (see the file).
set(JF_IT_FEATURE_TESTS
    "test_clean_stop:pipeline_timeout:BOTH" "test_clean_stop:double_signal:BOTH"
    "test_clean_stop:launcher_signals:ONCE"
    "test_launcher_failures:gateway_fails:BOTH" "test_launcher_failures:usage_exit_codes:ONCE"
    "test_launcher_failures:lockstep_stall:BOTH" "test_launcher_failures:lockstep_wait_readers:ONCE" "test_launcher_failures:replay_lockstep_stall:ONCE"
    "test_live_adoption:fitter_stopped:BOTH" "test_live_adoption:gateway_and_fitter_restart:BOTH"
    "test_failover:kill_primary:BOTH"
    "test_zero:lockstep_zero_warm:BOTH" "test_zero:live_sim_standing:BOTH"
    "test_rezero:rezero_lockstep:BOTH" "test_rezero:rezero_webview:ONCE"
    "test_fleets:two_systems:BOTH" "test_fleets:duplicate_publisher:BOTH"
    "test_lossy_links:lossy_lockstep:ONCE" "test_lossy_links:lossy_best_effort:ONCE"
    "test_discovery_server:discovery_server:ONCE" "test_systemd_units:systemd_units:BOTH"
    "test_transport:shm_data_path:ONCE"
    "test_input_formats:gateway_dialect:ONCE" "test_input_formats:gateway_unit_message:ONCE"
    "test_input_formats:pipeline_default_args:ONCE"
    "test_sensor_lost:sensor_lost:ONCE" "test_sensor_lost:udp_ids_ready:ONCE"
    "test_fitter_priority:fitter_priority:ONCE"
    # fusion_throttled on UDP only: on SHM, in 1 of 17 runs (a fresh-clone CI run, idle machine),
    # the fusion that was NOT stopped received nothing for 353 ms while the other was stopped (a
    # row 416 ms late, bound 300 ms): a stopped SHM reader can hold up the others. Since measured
    # (tests/integration/diag_stopped_reader.py): 6 holds >= 100 ms in 500 stops over SHM, 0 in 500 over
    # UDP; 4 of the 6 with the gateway's write blocked on a mutex in SharedMemTransport::push_discard
    # (docs/ARCHITECTURE.md, "Overload"). The bound stays, the SHM variant is left out.
    "test_overload:fusion_stalled:BOTH" "test_overload:fusion_throttled:ONCE")
foreach(entry ${JF_IT_FEATURE_TESTS})
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 file)
  list(GET parts 1 t)
  list(GET parts 2 variants)
  jf_integration_test(${t} ${file} ${t} 240 ${variants})
endforeach()

# Hostile input (issue 9, section 1): domains 100-109.
jf_integration_test(hostile_udp test_hostile_input udp 180 BOTH)
jf_integration_test(hostile_limits_config test_hostile_input limits_config 180 ONCE)
