// jointflow-eval: compares an angle series with a reference, sweeps s_w x order, and draws the
// evaluation plots. The first argument picks the subcommand ("sweep", "plot"); anything else is
// the default comparison, so `jointflow-eval ANGLES.csv --ref REF.csv` works without a verb.
// (Dispatching here rather than with CLI11 subcommands keeps the default command's positional
// ANGLES argument from swallowing the words "sweep" and "plot".)
#include <cstring>
#include <iostream>

#include "commands.hpp"

int main(int argc, char** argv) {
  using namespace jointflow::evaltool;
  if (argc > 1 && std::strcmp(argv[1], "sweep") == 0) return run_sweep(argc - 1, argv + 1);
  if (argc > 1 && std::strcmp(argv[1], "plot") == 0) return run_plot(argc - 1, argv + 1);
  return run_compare(argc, argv);
}
