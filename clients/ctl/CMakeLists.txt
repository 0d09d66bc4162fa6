# jointflow-ctl: operator commands to the running services (re-zero a joint). Needs DDS.
if(JOINTFLOW_BUILD_DDS AND TARGET jointflow_svc_dds)
  add_executable(jointflow-ctl main.cpp)
  target_link_libraries(jointflow-ctl PRIVATE jointflow_svc_dds)
  target_compile_options(jointflow-ctl PRIVATE ${JOINTFLOW_WARNINGS})
  install(TARGETS jointflow-ctl RUNTIME DESTINATION bin)
endif()
