# Fuzz targets (issue 9): the interchange CSV reader, the config loader, the UDP packet decoder
# and the MCAP reader. Built only with -DJOINTFLOW_BUILD_FUZZ=ON, which scripts/sanitize.sh sets
# in its own build directory (clang, AddressSanitizer + UBSan, libFuzzer). In the normal build
# this folder only adds the ctest entry that runs `scripts/sanitize.sh --short` (label fuzz).
option(JOINTFLOW_BUILD_FUZZ "Build the fuzz targets (see scripts/sanitize.sh)" OFF)
# libfuzzer: link -fsanitize=fuzzer (clang); standalone: standalone_driver.cpp's seeded mutation
# loop, for compilers without libFuzzer.
set(JOINTFLOW_FUZZ_ENGINE "libfuzzer" CACHE STRING "libfuzzer or standalone")

if(NOT JOINTFLOW_BUILD_FUZZ)
  find_program(JF_CLANGXX NAMES clang++-14 clang++)
  if(JF_CLANGXX)
    add_test(NAME fuzz.sanitize_short
             COMMAND ${CMAKE_SOURCE_DIR}/scripts/sanitize.sh --short
                     --build-dir ${CMAKE_BINARY_DIR}/sanitize)
    set_tests_properties(fuzz.sanitize_short PROPERTIES LABELS fuzz TIMEOUT 900 RUN_SERIAL TRUE)
  endif()
  return()
endif()

function(jf_fuzz_target name)
  add_executable(${name} ${ARGN})
  if(JOINTFLOW_FUZZ_ENGINE STREQUAL "libfuzzer")
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  else()
    target_sources(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/standalone_driver.cpp)
  endif()
endfunction()

jf_fuzz_target(fuzz_csv fuzz_csv.cpp)
target_link_libraries(fuzz_csv PRIVATE jointflow_core)

jf_fuzz_target(fuzz_config fuzz_config.cpp)
target_link_libraries(fuzz_config PRIVATE jointflow_svc_base)

# udp_input.cpp is compiled in here: the gateway executable needs Fast DDS, its decoder does not.
jf_fuzz_target(fuzz_udp fuzz_udp.cpp ${CMAKE_SOURCE_DIR}/services/gateway/udp_input.cpp
               ${CMAKE_SOURCE_DIR}/services/gateway/sensor_stream.cpp)
target_include_directories(fuzz_udp PRIVATE ${CMAKE_SOURCE_DIR}/services/gateway)
target_link_libraries(fuzz_udp PRIVATE jointflow_svc_base)

jf_fuzz_target(fuzz_mcap fuzz_mcap.cpp)
target_link_libraries(fuzz_mcap PRIVATE jointflow_mcap)

add_executable(fuzz_make_seeds make_seeds.cpp)
target_link_libraries(fuzz_make_seeds PRIVATE jointflow_mcap jointflow_proto)
