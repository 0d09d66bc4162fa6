# jointflow-monitor: live per-joint table of the DDS angle/params topics. Needs the DDS services'
# shared library (services/common); the statistics themselves are in jointflow_core (eval).
if(JOINTFLOW_BUILD_DDS AND TARGET jointflow_svc_dds)
  add_executable(jointflow-monitor main.cpp)
  target_link_libraries(jointflow-monitor PRIVATE jointflow_svc_dds)
  target_compile_options(jointflow-monitor PRIVATE ${JOINTFLOW_WARNINGS})
  install(TARGETS jointflow-monitor RUNTIME DESTINATION bin)
endif()

# Live smoke test: needs the three services too.
if(TARGET jointflow-monitor AND TARGET jointflow-gateway AND TARGET jointflow-fitter AND TARGET jointflow-fusion)
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/monitor-test.pbtxt.in ${CMAKE_CURRENT_BINARY_DIR}/monitor-test.pbtxt @ONLY)
  add_test(NAME monitor_smoke
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/monitor_smoke_test.sh ${CMAKE_BINARY_DIR}/bin
                   ${CMAKE_CURRENT_BINARY_DIR}/monitor-test.pbtxt ${CMAKE_CURRENT_BINARY_DIR}/smoke)
  set_tests_properties(monitor_smoke PROPERTIES LABELS integration TIMEOUT 120 RUN_SERIAL TRUE)
endif()
