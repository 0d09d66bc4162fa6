#include "jointflow/boundary_grid.hpp"

#include "jointflow/fitter.hpp"
#include "jointflow/sample_rate.hpp"

namespace jointflow {

BoundaryGrid::BoundaryGrid(const FitterParams& resolved, double rate_hz)
    : rate_hz_(rate_hz),
      check_every_(static_cast<std::uint64_t>(resolved.check_every)),
      hop_(static_cast<std::uint64_t>(resolved.effective_hop())),
      window_(static_cast<std::uint64_t>(resolved.window)) {}

BoundaryGrid BoundaryGrid::of_resolved(const FitterParams& resolved, double rate_hz) {
  return BoundaryGrid(resolved, rate_hz);
}

BoundaryGrid BoundaryGrid::for_rate(const FitterParams& given, double rate_hz) {
  return BoundaryGrid(resolved_for_rate(given, rate_hz), rate_hz);
}

std::optional<BoundaryGrid> BoundaryGrid::once_known(const FitterParams& given,
                                                     std::optional<double> measured_rate_hz) {
  if (!needs_rate(given)) return for_rate(given, kFallbackRateHz);
  if (!measured_rate_hz) return std::nullopt;
  return for_rate(given, *measured_rate_hz);
}

}  // namespace jointflow
