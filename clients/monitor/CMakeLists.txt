# jointflow-monitor: live per-joint table of the DDS angle/params topics. Needs the DDS services'
# shared library (services/common); the statistics themselves are in jointflow_core (eval).
if(JOINTFLOW_BUILD_DDS AND TARGET jointflow_svc_dds)
  add_executable(jointflow-monitor main.cpp)
  target_link_libraries(jointflow-monitor PRIVATE jointflow_svc_dds)
  target_compile_options(jointflow-monitor PRIVATE ${JOINTFLOW_WARNINGS})
  install(TARGETS jointflow-monitor RUNTIME DESTINATION bin)
endif()
