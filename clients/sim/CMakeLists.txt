# jointflow-sim: command-line front end of the knee simulator in core (jointflow::sim).
find_package(CLI11 CONFIG REQUIRED)
add_executable(jointflow-sim main.cpp sim_args.cpp)
target_link_libraries(jointflow-sim PRIVATE jointflow_core CLI11::CLI11)
target_compile_options(jointflow-sim PRIVATE ${JOINTFLOW_WARNINGS})
