#include "joint_fusion_state.hpp"

#include <algorithm>

#include "jointflow/sample_rate.hpp"

namespace jointflow::svc {

namespace {
// The grid is given to LiveAdoption once the fusion knows it (JointFusionState::is_boundary).
LiveAdoptionParams live_adoption_params(const LoadedConfig& cfg) {
  LiveAdoptionParams p;
  p.stale_after_boundaries = cfg.stale_after_boundaries();
  return p;
}

// Samples whose identity LiveAdoption remembers: the fusion history, which bounds how far back a
// fit range can be placed anyway; capped so that an absurd history cannot make the per-boundary
// search (linear, newest first) slow.
std::size_t identity_window(const FusionParams& fp, const AngleFusion& fusion) {
  const double rate = fusion.rate_known() ? fusion.rate_hz() : kFallbackRateHz;
  const double history = fp.history > 0 ? double(fp.history) : fp.history_s * rate;
  return static_cast<std::size_t>(std::clamp(history, 64.0, 65536.0));
}
}  // namespace

OutputOrigin OutputOrigins::take(std::uint64_t index) {
  if (q_.empty() || index < base_) return {};
  const OutputOrigin o = index - base_ < q_.size() ? q_[index - base_] : OutputOrigin{};
  while (!q_.empty() && base_ <= index) {
    q_.pop_front();
    ++base_;
  }
  return o;
}

JointFusionState::JointFusionState(const JointConfig& spec, const LoadedConfig& cfg)
    : fusion(spec.params.fusion, spec.params.zero),
      live(live_adoption_params(cfg)),
      fusion_params_(spec.params.fusion),
      fitter_params_(spec.params.fitter) {}

bool JointFusionState::is_boundary(std::uint64_t index) {
  if (!grid_) {
    grid_ = BoundaryGrid::once_known(fitter_params_,
                                     fusion.rate_known() ? std::optional<double>(fusion.rate_hz()) : std::nullopt);
    if (!grid_) return false;
    live.adoption.set_grid(grid_->check_every(), identity_window(fusion_params_, fusion));
  }
  return grid_->is_boundary(index);
}

}  // namespace jointflow::svc
