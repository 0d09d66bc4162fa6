#pragma once
// Counts what happened during a run, for the one-line summary on stderr.
#include <cstddef>
#include <string>

#include "csv_output.hpp"
#include "jointflow/fusion.hpp"
#include "jointflow/params_update.hpp"
#include "jointflow/pipeline.hpp"

namespace jointflow::offline {

struct RunSummary {
  std::size_t rows = 0;
  std::size_t windows = 0;       // scheduled windows (BoundaryKind::Window)
  std::size_t fitted = 0;        // ... of which fitted and accepted
  std::size_t held = 0;          // ... of which held (low excitation / rejected fit)
  std::size_t initialising = 0;  // ... of which still without parameters
  std::size_t slip_refits = 0;   // slip refits (any boundary kind)
  std::size_t initialising_rows = 0;
  std::size_t repaired = 0;
  std::size_t gaps = 0;
  std::size_t rejected = 0;          // rows dropped as implausible (reader + core guard)
  std::string rejected_detail;       // by sensor and reason, "" if none
  double read_s = 0.0;
  double estimate_s = 0.0;
  double total_s = 0.0;

  void count(const ParamsUpdate& u, std::uint64_t previous_version);
  void count(const AngleOutput& a) {
    ++rows;
    if (a.status == AngleStatus::Initialising) ++initialising_rows;
  }
  std::string line(const std::string& output) const;
};

// One line saying what made the angle's zero (or why there is none).
std::string zero_summary(const FusionState& s, const PipelineParams& p);

}  // namespace jointflow::offline
