# jointflow_core: the estimation library. No DDS, no Protobuf: math, CSV I/O, simulator, metrics.
file(GLOB_RECURSE JOINTFLOW_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(jointflow_core STATIC ${JOINTFLOW_CORE_SOURCES})
target_include_directories(jointflow_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(jointflow_core PUBLIC Eigen3::Eigen)
target_compile_options(jointflow_core PRIVATE ${JOINTFLOW_WARNINGS})
