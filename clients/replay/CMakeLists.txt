# jointflow-replay: publishes recorded samples on DDS again. Needs the DDS types and services/common.
if(NOT (TARGET jointflow_record_dds AND TARGET jointflow_svc_dds))
  message(STATUS "clients/replay: DDS parts not available, jointflow-replay not built")
  return()
endif()
add_executable(jointflow-replay replay_main.cpp)
target_link_libraries(jointflow-replay PRIVATE jointflow_record_dds jointflow_svc_dds)
target_compile_options(jointflow-replay PRIVATE ${JOINTFLOW_WARNINGS})
