# jointflow-foxglove: live DDS topics -> Foxglove WebSocket protocol v1, with the recordings'
# Protobuf schemas. websocketpp on standalone asio (Debian: libwebsocketpp-dev, libasio-dev).
# jointflow_record_dds (clients/record: DDS -> recording Protobuf) is defined after this folder
# (alphabetical order), under the same condition as here; targets link by name at generate time.
if(NOT (JOINTFLOW_BUILD_DDS AND TARGET jointflow_dds_types AND TARGET jointflow_svc_dds))
  message(STATUS "clients/foxglove: DDS parts not built, jointflow-foxglove not built")
  return()
endif()
find_path(WEBSOCKETPP_INCLUDE_DIR websocketpp/server.hpp REQUIRED)
find_path(ASIO_INCLUDE_DIR asio.hpp REQUIRED)
find_package(Threads REQUIRED)
find_package(Protobuf REQUIRED)
find_package(spdlog REQUIRED)

# The protocol and the queue, without DDS (unit-tested in tests/foxglove).
add_library(jointflow_foxglove_ws STATIC ws_messages.cpp client_queue.cpp bridge_server.cpp)
target_include_directories(jointflow_foxglove_ws PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(jointflow_foxglove_ws SYSTEM PRIVATE ${WEBSOCKETPP_INCLUDE_DIR} ${ASIO_INCLUDE_DIR})
target_compile_definitions(jointflow_foxglove_ws PRIVATE ASIO_STANDALONE _WEBSOCKETPP_CPP11_STL_)
target_link_libraries(jointflow_foxglove_ws PUBLIC jointflow_core protobuf::libprotobuf spdlog::spdlog Threads::Threads)  # core: Status
target_compile_options(jointflow_foxglove_ws PRIVATE ${JOINTFLOW_WARNINGS})

add_executable(jointflow-foxglove main.cpp dds_feed.cpp)
target_link_libraries(jointflow-foxglove PRIVATE jointflow_foxglove_ws jointflow_record_dds jointflow_svc_dds)
target_compile_options(jointflow-foxglove PRIVATE ${JOINTFLOW_WARNINGS})
