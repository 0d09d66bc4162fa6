#pragma once
// The jointflow-eval subcommands. Each takes argv with its own name first (argv[0]) and returns
// the process exit code: 0 success, 1 data or I/O error, 2 usage error (from CLI11).
#include <CLI/CLI.hpp>

// CLI11 parsing with its message; --help exits 0 and every usage error 2 (CLI11's own codes,
// e.g. 105 for a failed check, are not jointflow's interface).
#define JF_EVAL_PARSE(app, argc, argv)            \
  try {                                           \
    (app).parse((argc), (argv));                  \
  } catch (const CLI::ParseError& e) {            \
    return (app).exit(e) == 0 ? 0 : 2;            \
  }

namespace jointflow::evaltool {

int run_compare(int argc, char** argv);  // jointflow-eval ANGLES.csv --ref REF.csv ...
int run_sweep(int argc, char** argv);    // jointflow-eval sweep INPUT.csv --windows ... --orders ...
int run_plot(int argc, char** argv);     // jointflow-eval plot timeline|slip|heatmap ...

}  // namespace jointflow::evaltool
