# jointflow_mcap: the MCAP subset jointflow writes and reads (records, CRC32, crash-safe chunked
# writer, size/duration splitting, truncation-tolerant reader, recover). No DDS, no Protobuf.
add_library(jointflow_mcap STATIC
  src/crc32.cpp
  src/record_codec.cpp
  src/writer.cpp
  src/split_writer.cpp
  src/reader.cpp
  src/recover.cpp)
target_include_directories(jointflow_mcap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                                 ${CMAKE_SOURCE_DIR}/core/include)  # status.hpp
target_compile_options(jointflow_mcap PRIVATE ${JOINTFLOW_WARNINGS})

# jointflow_recording: jointflow's use of MCAP, still DDS-free: the Protobuf messages of
# idl/recording.proto (generated here, not in idl/), their FileDescriptorSet schemas, the topic
# and metadata conventions, and the file-level tools behind `info` and `export`.
find_package(Protobuf REQUIRED)
set(JF_REC_PROTO ${CMAKE_SOURCE_DIR}/idl/recording.proto)
set(JF_REC_OUT ${CMAKE_CURRENT_BINARY_DIR}/proto)
add_custom_command(
  OUTPUT ${JF_REC_OUT}/recording.pb.cc ${JF_REC_OUT}/recording.pb.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${JF_REC_OUT}
  COMMAND protobuf::protoc --cpp_out=${JF_REC_OUT} -I ${CMAKE_SOURCE_DIR}/idl ${JF_REC_PROTO}
  DEPENDS ${JF_REC_PROTO} protobuf::protoc
  COMMENT "protoc recording.proto"
  VERBATIM)
add_library(jointflow_recording STATIC
  ${JF_REC_OUT}/recording.pb.cc
  src/recording/descriptor_set.cpp
  src/recording/conventions.cpp
  src/recording/inspect.cpp
  src/recording/recording_writer.cpp)
target_include_directories(jointflow_recording PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(jointflow_recording SYSTEM PUBLIC ${JF_REC_OUT})
target_link_libraries(jointflow_recording PUBLIC jointflow_mcap protobuf::libprotobuf)
target_compile_definitions(jointflow_recording PRIVATE JOINTFLOW_VERSION="${PROJECT_VERSION}")
# Warnings for our sources only; the generated file is not ours to fix.
set_source_files_properties(src/recording/descriptor_set.cpp src/recording/conventions.cpp
                            src/recording/inspect.cpp src/recording/recording_writer.cpp PROPERTIES COMPILE_OPTIONS "${JOINTFLOW_WARNINGS}")
