# services_throughput: a benchmark (run by hand, not a test); see docs/SERVICES-BENCH.md.
if(JOINTFLOW_BUILD_DDS)
  add_executable(services_throughput services_throughput.cpp)
  target_link_libraries(services_throughput PRIVATE jointflow_svc_dds)
  target_compile_definitions(services_throughput PRIVATE JF_DEFAULT_QOS="${CMAKE_SOURCE_DIR}/deploy/jointflow-qos.xml")
  target_compile_options(services_throughput PRIVATE ${JOINTFLOW_WARNINGS})
endif()
