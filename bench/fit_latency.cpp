// The longest single ParameterFitter::push() (CPU time of this thread) over an interchange CSV:
// how long a fitter can be deaf to SIGTERM/SIGINT, since a service checks for shutdown between
// samples. Used for the worst case at the config range limits (README, "Config ranges").
//   jointflow_fit_latency FILE.csv WINDOW ORDER MULTISTART_GRID
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>

#include "jointflow/fitter.hpp"
#include "jointflow/io/interchange_csv.hpp"

namespace {
double cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr,
                 "usage: %s FILE.csv WINDOW ORDER MULTISTART_GRID\n"
                 "Prints the longest single ParameterFitter::push() in CPU seconds.\n",
                 argv[0]);
    return argc == 2 && std::string(argv[1]) == "--help" ? 0 : 2;
  }
  auto rec = jointflow::io::read_interchange_csv(argv[1]);
  if (!rec) {
    std::fprintf(stderr, "%s\n", rec.status().message().c_str());
    return 1;
  }
  jointflow::FitterParams p;
  p.window = std::atoi(argv[2]);
  p.order = std::atoi(argv[3]);
  p.multistart_grid = std::atoi(argv[4]);
  if (auto st = jointflow::validate(p); !st) {
    std::fprintf(stderr, "%s\n", st.message().c_str());
    return 2;
  }
  jointflow::ParameterFitter f(p, {});
  double worst = 0.0, total = 0.0;
  std::size_t at = 0;
  for (std::size_t i = 0; i < rec->samples.size(); ++i) {
    const double t0 = cpu_s();
    (void)f.push(rec->samples[i]);
    const double dt = cpu_s() - t0;
    total += dt;
    if (dt > worst) {
      worst = dt;
      at = i;
    }
  }
  std::printf("window %d order %d multistart_grid %d: %zu samples, longest push %.3f s CPU (sample %zu), all %.2f s\n",
              p.window, p.order, p.multistart_grid, rec->samples.size(), worst, at, total);
  return 0;
}
