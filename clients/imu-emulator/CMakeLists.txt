# Needs no DDS: it talks UDP/Protobuf to jointflow-gateway.
add_executable(jointflow-imu-emulator main.cpp)
target_link_libraries(jointflow-imu-emulator PRIVATE jointflow_svc_base)
target_compile_options(jointflow-imu-emulator PRIVATE ${JOINTFLOW_WARNINGS})
