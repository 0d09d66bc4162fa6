#pragma once
// The jointflow-eval subcommands. Each takes argv with its own name first (argv[0]) and returns
// the process exit code: 0 success, 1 data or I/O error, 2 usage error (from CLI11).
namespace jointflow::evaltool {

int run_compare(int argc, char** argv);  // jointflow-eval ANGLES.csv --ref REF.csv ...
int run_sweep(int argc, char** argv);    // jointflow-eval sweep INPUT.csv --windows ... --orders ...
int run_plot(int argc, char** argv);     // jointflow-eval plot timeline|slip|heatmap ...

}  // namespace jointflow::evaltool
