if(JOINTFLOW_BUILD_DDS)
  add_executable(jointflow-fusion main.cpp fusion_service.cpp joint_fusion_state.cpp lockstep_boundaries.cpp live_params.cpp
                                command_handler.cpp joint_params_take.cpp angle_publisher.cpp)
  target_include_directories(jointflow-fusion PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(jointflow-fusion PRIVATE jointflow_svc_dds)
  target_compile_options(jointflow-fusion PRIVATE ${JOINTFLOW_WARNINGS})
endif()
