#include "run_summary.hpp"

#include <cstdio>

namespace jointflow::offline {

void RunSummary::count(const ParamsUpdate& u, std::uint64_t previous_version) {
  if (is_slip_refit(u, previous_version)) ++slip_refits;
  if (u.kind != BoundaryKind::Window) return;
  ++windows;
  switch (u.status) {
    case FitStatus::Fitted:
      ++fitted;
      break;
    case FitStatus::Held:
      ++held;
      break;
    case FitStatus::Initialising:
      ++initialising;
      break;
    case FitStatus::SlipRefit:
      break;  // counted above
  }
}

std::string RunSummary::line(const std::string& output) const {
  char buf[1024];
  const double rate = estimate_s > 0.0 ? static_cast<double>(rows) / estimate_s : 0.0;
  std::snprintf(buf, sizeof buf,
                "jointflow-offline: %zu rows (%zu initialising, %zu values repaired, %zu gaps, "
                "%zu rows rejected%s%s); "
                "%zu windows: %zu fitted, %zu held, %zu without parameters; %zu slip refits; "
                "read %.1f ms, estimate %.1f ms, total %.1f ms, %.0f samples/s -> %s",
                rows, initialising_rows, repaired, gaps, rejected,
                rejected_detail.empty() ? "" : ": ", rejected_detail.c_str(),
                windows, fitted, held, initialising,
                slip_refits, 1e3 * read_s, 1e3 * estimate_s, 1e3 * total_s, rate, output.c_str());
  return buf;
}

std::string zero_summary(const FusionState& s, const PipelineParams& p) {
  char buf[320];
  if (s.zero_source == ZeroSource::Uncalibrated) {
    const char* why = "the angle is right up to a constant; give --zero-standing or --zero-at for an absolute angle";
    if (p.zero.standing.enabled && !s.standing.found())
      why = "--zero-standing: no span with both sensors still was found";
    else if (p.zero.at.enabled || p.zero.standing.enabled)
      why = "the zero span had no parameters or samples to settle on";
    std::snprintf(buf, sizeof buf, "zero: uncalibrated (%s)", why);
  } else {
    std::snprintf(buf, sizeof buf, "zero: %s (the mean angle over t = %.6g .. %.6g s set to %.6g deg)",
                  to_string(s.zero_source), s.zero_t0, s.zero_t1, s.zero_deg);
  }
  return buf;
}

}  // namespace jointflow::offline
