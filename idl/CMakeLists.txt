# Generated code only: DDS types (fastddsgen) and Protobuf messages (protoc), built at build time
# into the build tree. Nothing generated is committed. idl/recording*.proto belong to another
# component and are not built here.
find_package(Protobuf REQUIRED)

# --- Protobuf: the config schema and the UDP packet of the IMU boards (no DDS needed) ---
set(JF_PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/proto)
set(JF_PROTO_SRCS)
foreach(name config imu_packet)
  set(src ${CMAKE_CURRENT_SOURCE_DIR}/${name}.proto)
  add_custom_command(
    OUTPUT ${JF_PROTO_OUT}/${name}.pb.cc ${JF_PROTO_OUT}/${name}.pb.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${JF_PROTO_OUT}
    COMMAND protobuf::protoc --cpp_out=${JF_PROTO_OUT} -I ${CMAKE_CURRENT_SOURCE_DIR} ${src}
    DEPENDS ${src} protobuf::protoc
    COMMENT "protoc ${name}.proto"
    VERBATIM)
  list(APPEND JF_PROTO_SRCS ${JF_PROTO_OUT}/${name}.pb.cc)
endforeach()
add_library(jointflow_proto STATIC ${JF_PROTO_SRCS})
target_include_directories(jointflow_proto SYSTEM PUBLIC ${JF_PROTO_OUT})
target_link_libraries(jointflow_proto PUBLIC protobuf::libprotobuf)

# --- DDS types ---
if(JOINTFLOW_BUILD_DDS)
  find_package(fastcdr 1.0 REQUIRED)
  find_package(fastrtps 2.9 REQUIRED)
  find_program(FASTDDSGEN fastddsgen REQUIRED)
  set(JF_DDS_OUT ${CMAKE_CURRENT_BINARY_DIR}/dds)
  set(idl ${CMAKE_CURRENT_SOURCE_DIR}/jointflow.idl)
  set(JF_DDS_SRCS ${JF_DDS_OUT}/jointflow.cxx ${JF_DDS_OUT}/jointflowPubSubTypes.cxx)
  add_custom_command(
    OUTPUT ${JF_DDS_SRCS} ${JF_DDS_OUT}/jointflow.h ${JF_DDS_OUT}/jointflowPubSubTypes.h
    # fastddsgen exits 255 if the output directory does not exist.
    COMMAND ${CMAKE_COMMAND} -E make_directory ${JF_DDS_OUT}
    COMMAND ${FASTDDSGEN} -replace -cs -d ${JF_DDS_OUT} ${idl}
    DEPENDS ${idl}
    COMMENT "fastddsgen jointflow.idl"
    VERBATIM)
  add_library(jointflow_dds_types STATIC ${JF_DDS_SRCS})
  target_include_directories(jointflow_dds_types SYSTEM PUBLIC ${JF_DDS_OUT})
  target_link_libraries(jointflow_dds_types PUBLIC fastcdr fastrtps)
endif()
