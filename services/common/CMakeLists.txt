# Shared by the services and clients: config loading, logging/CLI/signals, replay sources,
# pairing, angle CSV (jointflow_svc_base, no DDS) and the DDS participant wrapper
# (jointflow_svc_dds).
find_package(spdlog REQUIRED)
find_package(CLI11 QUIET CONFIG)  # Debian's libcli11-dev is header-only; the include is enough

add_library(jointflow_svc_base STATIC
  src/config.cpp src/process.cpp src/sources.cpp src/pairing.cpp src/angle_csv.cpp
  src/input_limits_config.cpp src/config_ranges.cpp src/shm_ports.cpp)
target_include_directories(jointflow_svc_base PUBLIC include)
target_link_libraries(jointflow_svc_base PUBLIC jointflow_core jointflow_proto spdlog::spdlog)
target_compile_options(jointflow_svc_base PRIVATE ${JOINTFLOW_WARNINGS})

if(JOINTFLOW_BUILD_DDS)
  add_library(jointflow_svc_dds STATIC src/dds.cpp src/convert.cpp src/imu_input.cpp src/imu_frame_codec.cpp src/angle_frame_codec.cpp src/angle_input.cpp src/fitter_failover.cpp
    src/publisher_watch.cpp src/zero_client.cpp src/consumer_gate.cpp)
  target_link_libraries(jointflow_svc_dds PUBLIC jointflow_svc_base jointflow_dds_types)
  target_compile_options(jointflow_svc_dds PRIVATE ${JOINTFLOW_WARNINGS})
endif()
