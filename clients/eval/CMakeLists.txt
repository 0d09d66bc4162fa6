# jointflow-eval: accuracy metrics, s_w x order sweep and SVG/HTML plots.
# svg_plot is a small library of its own so other clients (and tests) can draw with it.
add_library(jointflow_svg_plot STATIC svg_plot.cpp)
target_include_directories(jointflow_svg_plot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(jointflow_svg_plot PRIVATE ${JOINTFLOW_WARNINGS})

find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp)
if(NOT CLI11_INCLUDE_DIR)
  message(WARNING "CLI11 (libcli11-dev) not found: jointflow-eval is not built")
  return()
endif()

add_executable(jointflow-eval
  main.cpp compare_command.cpp sweep_command.cpp plot_command.cpp
  csv_table.cpp json_writer.cpp eval_inputs.cpp sweep_table.cpp figures.cpp png_render.cpp)
target_include_directories(jointflow-eval PRIVATE ${CLI11_INCLUDE_DIR})
target_link_libraries(jointflow-eval PRIVATE jointflow_core jointflow_svg_plot)
target_compile_options(jointflow-eval PRIVATE ${JOINTFLOW_WARNINGS})
install(TARGETS jointflow-eval RUNTIME DESTINATION bin)
