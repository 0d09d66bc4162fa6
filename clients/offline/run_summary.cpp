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

}  // namespace jointflow::offline
