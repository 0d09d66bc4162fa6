# jointflow-record: `record` (DDS subscriber -> MCAP) and the DDS-free file commands
# (info, recover, export). Without DDS the file commands are still built.
find_package(spdlog REQUIRED)
if(NOT TARGET jointflow_svc_base)
  message(STATUS "clients/record: services/common not present yet, jointflow-record not built")
  return()
endif()

# DDS <-> Protobuf conversion, shared with jointflow-replay.
if(JOINTFLOW_BUILD_DDS AND TARGET jointflow_dds_types)
  add_library(jointflow_record_dds STATIC src/dds_proto.cpp)
  target_include_directories(jointflow_record_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(jointflow_record_dds PUBLIC jointflow_recording jointflow_dds_types)
  target_compile_options(jointflow_record_dds PRIVATE ${JOINTFLOW_WARNINGS})
endif()

# export --params writes jointflow-offline's params CSV with offline's own writer (one layout, one
# implementation): its csv_output.cpp is compiled in here too.
add_executable(jointflow-record src/main.cpp src/info_command.cpp src/export_command.cpp
                                ${PROJECT_SOURCE_DIR}/clients/offline/csv_output.cpp)
target_include_directories(jointflow-record PRIVATE ${PROJECT_SOURCE_DIR}/clients/offline)
target_link_libraries(jointflow-record PRIVATE jointflow_recording jointflow_svc_base)
target_compile_options(jointflow-record PRIVATE ${JOINTFLOW_WARNINGS})
if(TARGET jointflow_record_dds AND TARGET jointflow_svc_dds)
  target_sources(jointflow-record PRIVATE src/recorder.cpp)
  target_link_libraries(jointflow-record PRIVATE jointflow_record_dds jointflow_svc_dds)
  target_compile_definitions(jointflow-record PRIVATE JOINTFLOW_RECORD_DDS=1)
endif()
