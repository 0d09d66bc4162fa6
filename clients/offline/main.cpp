// jointflow-offline: reads an interchange CSV, runs jointflow::Pipeline sample by sample (the
// same code path, in the same order, as the lockstep services) and writes one angle row per
// input row. Option handling is in offline_options.cpp, output files in csv_output.cpp.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "csv_output.hpp"
#include "mot_output.hpp"
#include "jointflow/io/interchange_csv.hpp"
#include "jointflow/io/sensor_files.hpp"
#include "jointflow/pipeline.hpp"
#include "offline_options.hpp"
#include "progress.hpp"
#include "reference_check.hpp"
#include "run_summary.hpp"
#include "zero_spec.hpp"

namespace {

using namespace jointflow;
using namespace jointflow::offline;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

int fail(int code, const std::string& message) {
  std::fprintf(stderr, "jointflow-offline: error: %s\n", message.c_str());
  return code;
}

void print_warnings(const io::InterchangeRecording& rec, const OfflineOptions& opt) {
  if (opt.quiet) return;
  const std::size_t n = rec.warnings.size();
  const std::size_t shown =
      opt.max_warnings == 0 ? n : std::min(n, static_cast<std::size_t>(opt.max_warnings));
  for (std::size_t i = 0; i < shown; ++i)
    std::fprintf(stderr, "jointflow-offline: warning: %s\n", rec.warnings[i].c_str());
  if (shown < n)
    std::fprintf(stderr,
                 "jointflow-offline: warning: ... and %zu more warnings (%zu repaired values, "
                 "%zu time gaps in total; --max-warnings 0 shows all)\n",
                 n - shown, rec.repaired_values, rec.time_gaps);
}

int run(int argc, char** argv) {
  const Clock::time_point t_start = Clock::now();
  OfflineOptions opt;
  if (int code = parse_command_line(argc, argv, opt); code >= 0) return code;

  PipelineParams params;
  io::CsvReadOptions read_opt;
  if (const Status s = build_params(opt, params, read_opt); !s) return fail(kExitUsage, s.message());
  std::vector<RezeroSpec> rezeros;  // --rezero-at, in the order given
  for (const std::string& text : opt.rezero_at) {
    const auto r = parse_rezero_spec(text);
    if (!r) return fail(kExitUsage, r.status().message());
    rezeros.push_back(*r);
  }
  if (!opt.params_in.empty()) {
    Result<WarmStart> w = read_params_file(opt.params_in);
    if (!w) return fail(kExitUsage, "--params-in: " + w.status().message());
    params.fitter.warm_start = *w;
    if (Status s = validate(params.fitter); !s) return fail(kExitUsage, "--params-in: " + s.message());
  }

  RunSummary sum;
  const Clock::time_point t_read = Clock::now();
  Result<io::InterchangeRecording> rec = Status::ok();
  if (opt.thigh.empty()) {
    rec = io::read_interchange_csv(opt.input, read_opt);
  } else {
    io::SensorVendor vendor{};
    io::parse_sensor_vendor(opt.vendor, vendor);  // checked by the option parser
    auto joined = io::read_sensor_pair(opt.thigh, opt.shank, vendor, read_opt);
    if (!joined) return fail(kExitUsage, joined.status().message());
    if (!opt.quiet) std::fprintf(stderr, "jointflow-offline: %s\n", joined->stats.describe().c_str());
    rec = std::move(joined->rec);
  }
  sum.read_s = seconds_since(t_read);
  if (!rec) return fail(kExitUsage, rec.status().message());
  print_warnings(*rec, opt);
  sum.repaired = rec->repaired_values;
  sum.gaps = rec->time_gaps;
  RejectCounts rejected = rec->rejected;

  const std::vector<ImuPairSample>& samples = rec->samples;
  const ZeroReference& z = params.zero.at;
  if (z.enabled && (z.t1 < samples.front().t || z.t0 > samples.back().t)) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "--zero-at %.6g:%.6g lies outside the recording (t = %.6g .. %.6g s)", z.t0, z.t1,
                  samples.front().t, samples.back().t);
    return fail(kExitUsage, buf);
  }

  // The sample counts the estimator will use: derived, as the fitter derives them, from the rate
  // of the first time stamps (sample_rate.hpp).
  std::vector<double> first_t;
  for (std::size_t i = 0; i < samples.size() && i < static_cast<std::size_t>(kRateProbeSamples); ++i)
    first_t.push_back(samples[i].t);
  const double probe_rate = rate_from_timestamps(first_t.data(), first_t.size());
  const FitterParams in_use = resolved_for_rate(params.fitter, probe_rate);
  if (!opt.quiet && samples.size() < static_cast<std::size_t>(in_use.window))
    std::fprintf(stderr,
                 "jointflow-offline: warning: the recording has %zu rows, fewer than the window (%d samples): "
                 "no window will be fitted and every angle will be nan\n",
                 samples.size(), in_use.window);

  if (!opt.quiet && samples.size() > 1 && samples.back().t > samples.front().t) {
    const double rate = static_cast<double>(samples.size() - 1) / (samples.back().t - samples.front().t);
    const std::string advice = window_duration_advice(in_use.window, rate);
    if (!advice.empty()) std::fprintf(stderr, "jointflow-offline: warning: --%s\n", advice.c_str());
  }

  CsvOutput out;
  if (const Status s = out.open(opt.output); !s) return fail(kExitFailure, s.message());
  CsvOutput params_out;
  const bool want_params = !opt.params_out.empty();
  if (want_params) {
    if (const Status s = params_out.open(opt.params_out); !s) return fail(kExitFailure, s.message());
  }
  const bool mot = opt.format == "mot";
  std::vector<MotRow> mot_rows;  // --format mot: written at the end (the header counts the rows)
  std::size_t mot_nan_rows = 0;
  if (!mot) {
    out.buffer() += io::kAngleCsvHeader;
    out.row_done();
  }
  if (want_params) {
    params_out.buffer() += kParamsCsvHeader;
    params_out.row_done();
  }

  // The output must be exactly one row per input row the guard passes, in order: the comparison with the
  // services relies on it, so a mismatch is reported as an internal error, not papered over.
  std::uint64_t expected_index = 0;
  bool order_broken = false;
  std::vector<double> angle_deg;  // kept for the reference summary only
  if (rec->has_ref) angle_deg.reserve(samples.size());
  auto on_angle = [&](const AngleOutput& a) {
    if (a.index != expected_index) order_broken = true;
    ++expected_index;
    if (rec->has_ref) angle_deg.push_back(io::rad_to_deg(a.angle));
    sum.count(a);
    if (mot) {
      const double deg = io::rad_to_deg(a.angle);
      if (std::isnan(deg))
        ++mot_nan_rows;
      else
        mot_rows.push_back({a.t, deg});
      return;
    }
    io::append_angle_csv_row(out.buffer(), a);
    out.row_done();
  };
  std::uint64_t last_version = 0;
  WarmStart last_params;  // for --params-save: the parameters in use at the end
  auto on_params = [&](const ParamsUpdate& u) {
    sum.count(u, last_version);
    if (u.has_params && (!last_params.enabled || u.version != last_version)) {
      last_params.enabled = true;
      last_params.params = u.params;
      // The RMS e_j of the fit that made these parameters; a seed that was never refitted keeps
      // its own (the seeded boundary updates carry no fit).
      last_params.cost_j = u.version == 1 && params.fitter.warm_start.enabled ? params.fitter.warm_start.cost_j
                                                                              : u.cost_j;
    }
    if (want_params && params_row_wanted(u, last_version)) {
      append_params_row(params_out.buffer(), u);
      params_out.row_done();
    }
    last_version = u.version;
  };

  const Clock::time_point t_est = Clock::now();
  Progress progress(samples.size(), opt.progress, opt.quiet);
  Pipeline pipeline(params, on_angle, on_params);
  // Input rows the core's guard passes on (all of them after the reader's checks, unless time
  // jumps by more than InputGuardParams::max_time_step_s): the rows that get an output row.
  std::vector<std::size_t> used;
  used.reserve(samples.size());
  // --rezero-at: by index at once; by time at the first row at or after T, at the index that row
  // gets (the count of rows the guard has passed so far), as the fusion service places a command
  // at its next output.
  std::vector<bool> rezero_sent(rezeros.size(), false);
  const auto send_rezero = [&](std::size_t k, std::uint64_t index) {
    rezero_sent[k] = true;
    if (Status st = pipeline.request_zero({index, rezeros[k].angle_deg, rezeros[k].last_s, k}); !st)
      std::fprintf(stderr, "jointflow-offline: --rezero-at '%s': %s\n", opt.rezero_at[k].c_str(), st.message().c_str());
  };
  for (std::size_t k = 0; k < rezeros.size(); ++k)
    if (rezeros[k].by_index) send_rezero(k, rezeros[k].index);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    for (std::size_t k = 0; k < rezeros.size(); ++k)
      if (!rezero_sent[k] && samples[i].t >= rezeros[k].t) send_rezero(k, pipeline.guard().accepted());
    const std::uint64_t before = pipeline.guard().accepted();
    pipeline.push(samples[i]);
    if (pipeline.guard().accepted() != before) used.push_back(i);
    progress.update(i + 1);
  }
  pipeline.finish();
  progress.done();
  // What became of each re-zero (the same outcomes the fusion service answers with).
  std::vector<ZeroCommandOutcome> outcomes = pipeline.take_command_outcomes();
  for (std::size_t k = 0; k < rezeros.size(); ++k)
    if (!rezero_sent[k]) outcomes.push_back({k, false, 0, 0, 0, rezeros[k].angle_deg, rezeros[k].last_s, "T is after the last row"});
  if (!opt.quiet)
    for (const ZeroCommandOutcome& o : outcomes) {
      if (o.applied)
        std::fprintf(stderr, "re-zero %s: applied at sample %llu (t = %.6g s), mean over %.6g..%.6g s = %g deg\n",
                     opt.rezero_at[o.id].c_str(), static_cast<unsigned long long>(o.apply_index), o.t1, o.t0, o.t1,
                     o.angle_deg);
      else
        std::fprintf(stderr, "re-zero %s: rejected: %s\n", opt.rezero_at[o.id].c_str(), o.reason.c_str());
    }
  sum.estimate_s = seconds_since(t_est);

  rejected.merge(pipeline.guard().rejected());
  sum.rejected = static_cast<std::size_t>(rejected.total());
  sum.rejected_detail = rejected.describe("T", "S");
  if (order_broken || sum.rows != used.size())
    return fail(kExitFailure, "internal error: the pipeline produced " + std::to_string(sum.rows) +
                                  " rows (out of order: " + (order_broken ? "yes" : "no") +
                                  ") for " + std::to_string(used.size()) + " input rows passed on");
  if (mot) {
    out.buffer() += mot_text("jointflow-offline " + opt.mot_column, opt.mot_column, mot_rows);
    if (!opt.quiet && mot_nan_rows > 0)
      std::fprintf(stderr,
                   "jointflow-offline: --format mot: %zu rows without an angle yet (initialising) left "
                   "out, %zu written\n",
                   mot_nan_rows, mot_rows.size());
  }
  if (const Status s = out.commit(); !s) return fail(kExitFailure, s.message());
  if (want_params) {
    if (const Status s = params_out.commit(); !s) return fail(kExitFailure, s.message());
  }
  if (!opt.params_save.empty()) {
    if (!last_params.enabled) return fail(kExitFailure, "--params-save: no parameters were fitted; nothing to save");
    if (Status s = write_params_file(opt.params_save, last_params); !s) return fail(kExitFailure, s.message());
  }
  sum.total_s = seconds_since(t_start);
  if (!opt.quiet) {
    std::fprintf(stderr, "%s\n", sum.line(out.path()).c_str());
    std::fprintf(stderr, "%s\n", zero_summary(pipeline.fusion().state(), params).c_str());
    if (rec->has_ref) {
      std::vector<double> t, ref;
      for (std::size_t i : used) {
        t.push_back(samples[i].t);
        ref.push_back(rec->ref_deg[i]);
      }
      const std::string ref_line = reference_summary(t, angle_deg, ref);
      if (!ref_line.empty()) std::fprintf(stderr, "%s\n", ref_line.c_str());
    }
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    return fail(kExitFailure, std::string("internal error: ") + e.what());
  } catch (...) {
    return fail(kExitFailure, "internal error (unknown exception)");
  }
}
