// Core benchmarks (issue: information vs literal EKF form; pipeline throughput).
// Run: build/bin/jointflow_bench
// The literal/information ratio is BM_EkfLiteral's time over BM_EkfInformation's, from one run;
// measured numbers are in docs/ACCURACY.md.
#include <benchmark/benchmark.h>

#include <random>

#include "jointflow/constrained_ekf.hpp"
#include "jointflow/io/interchange_csv.hpp"
#include "jointflow/pipeline.hpp"
#include "jointflow/sim/simulate.hpp"
#include "jointflow/window_fit.hpp"

namespace jf = jointflow;

namespace {
// One window of s_w = 500 rows of a 4-parameter (axis) problem.
struct Window {
  Eigen::MatrixXd h;
  Eigen::VectorXd res;
  jf::NormalEquations<4> ne;
  jf::EkfState<4> prior{Eigen::Vector4d::Zero(), Eigen::Matrix4d::Identity()};
  explicit Window(int n) : h(n, 4), res(n) {
    std::mt19937 rng(3);
    std::normal_distribution<double> nd(0.0, 1.0);
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < 4; ++k) h(i, k) = nd(rng);
      res[i] = nd(rng);
      ne.add(h.row(i), -res[i]);
    }
  }
};
}  // namespace

// Order 6 iterations of the correction on a 500-sample window; the normal equations are formed
// from H each iteration, as the fitter does.
static void BM_EkfInformation(benchmark::State& state) {
  Window w(500);
  for (auto _ : state) {
    jf::EkfState<4> st = w.prior;
    for (int it = 0; it < 6; ++it) {
      jf::NormalEquations<4> ne;
      for (int i = 0; i < 500; ++i) ne.add(w.h.row(i), -w.res[i]);
      st = jf::information_update<4>(st, ne, 1e-3, 1e-3);
    }
    benchmark::DoNotOptimize(st.x);
  }
}
BENCHMARK(BM_EkfInformation)->Unit(benchmark::kMicrosecond);

static void BM_EkfLiteral(benchmark::State& state) {
  Window w(500);
  for (auto _ : state) {
    jf::EkfState<4> st = w.prior;
    for (int it = 0; it < 6; ++it) st = jf::literal_update<4>(st, w.h, w.res, 1e-3, 1e-3);
    benchmark::DoNotOptimize(st.x);
  }
}
BENCHMARK(BM_EkfLiteral)->Unit(benchmark::kMicrosecond)->Iterations(3);

namespace {
// Pipeline (fitter + fusion) over a whole stream per iteration; items = sample pairs.
void run_throughput(benchmark::State& state, const std::vector<jf::ImuPairSample>& samples) {
  std::size_t n = 0;
  for (auto _ : state) {
    std::size_t count = 0;
    jf::Pipeline p(jf::PipelineParams{}, [&](const jf::AngleOutput&) { ++count; });
    for (const auto& s : samples) p.push(s);
    p.finish();
    n += count;
    benchmark::DoNotOptimize(count);
  }
  state.SetItemsProcessed(static_cast<int64_t>(n));
}
}  // namespace

// A real recording (47 s): includes the one-off multi-start of the first fit.
static void BM_PipelineThroughput(benchmark::State& state) {
  auto rec = jf::io::read_interchange_csv(std::string(JOINTFLOW_DATA_DIR) + "/openaxes_circle-100.csv");
  if (!rec.is_ok()) {
    state.SkipWithError(rec.status().message().c_str());
    return;
  }
  run_throughput(state, rec->samples);
}
BENCHMARK(BM_PipelineThroughput)->Unit(benchmark::kMillisecond);

// 10 minutes of simulated gait at 100 Hz: the multi-start is amortised as in a long session.
static void BM_PipelineThroughputLongGait(benchmark::State& state) {
  jf::sim::SimParams sp;
  sp.duration_s = 600;
  sp.gyr_noise = 0.01;
  sp.acc_noise = 0.05;
  auto sim = jf::sim::simulate(sp);
  if (!sim.is_ok()) {
    state.SkipWithError(sim.status().message().c_str());
    return;
  }
  run_throughput(state, sim->samples);
}
BENCHMARK(BM_PipelineThroughputLongGait)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
