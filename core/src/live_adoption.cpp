#include "jointflow/live_adoption.hpp"

#include <algorithm>

namespace jointflow {

LiveAdoption::LiveAdoption(const LiveAdoptionParams& p) : p_(p) { set_grid(p_.check_every, p_.identity_window); }

void LiveAdoption::set_grid(std::uint64_t check_every, std::size_t identity_window) {
  p_.check_every = std::max<std::uint64_t>(check_every, 1);
  p_.identity_window = std::max<std::size_t>(
      identity_window, static_cast<std::size_t>((p_.stale_after_boundaries + 1) * p_.check_every));
}

void LiveAdoption::sample(std::uint64_t index, std::int64_t timestamp_ns) {
  seen_.push_back({timestamp_ns, index});
  while (seen_.size() > p_.identity_window) seen_.pop_front();
}

void LiveAdoption::receive(const FitterUpdate& u) {
  pending_.push_back({u, 0});
  // Bounded: a fitter far ahead of a stalled fusion needs only its newest few kept.
  while (pending_.size() > p_.stale_after_boundaries + 2) pending_.pop_front();
}

std::optional<std::uint64_t> LiveAdoption::find(std::int64_t timestamp_ns) const {
  for (auto it = seen_.rbegin(); it != seen_.rend(); ++it)
    if (it->timestamp_ns == timestamp_ns) return it->index;
  return std::nullopt;
}

// The fitter has already seen a sample this fusion has not pushed yet (it is ahead, or this
// fusion works through a backlog). Not found and not newer: older than the window, or from a
// stream this fusion never saw (e.g. parameters kept from before this fusion started).
bool LiveAdoption::ahead(const FitterUpdate& u) const {
  return !seen_.empty() && u.boundary_timestamp_ns > seen_.back().timestamp_ns &&
         !find(u.boundary_timestamp_ns);
}

AdoptionDecision LiveAdoption::at_boundary(std::uint64_t b) {
  AdoptionDecision d;
  const std::int64_t limit = static_cast<std::int64_t>(p_.stale_after_boundaries * p_.check_every);
  // Take the newest received update that is not ahead; keep the ahead ones for later
  // boundaries (for at most stale_after_boundaries: a timestamp that never shows up here, e.g.
  // from before a gateway restart, must not keep the status fresh).
  std::optional<std::size_t> take;
  for (std::size_t i = pending_.size(); i-- > 0;)
    if (!ahead(pending_[i].u)) {
      take = i;
      break;
    }
  if (take) {
    current_ = pending_[*take].u;
    current_local_ = find(current_->boundary_timestamp_ns);
    pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(*take) + 1);
  }
  bool waiting_ahead = false;
  for (auto& p : pending_) waiting_ahead = waiting_ahead || ++p.boundaries_waited <= p_.stale_after_boundaries;
  while (!pending_.empty() && pending_.front().boundaries_waited > p_.stale_after_boundaries) pending_.pop_front();
  if (!current_) {
    d.freshness = waiting_ahead ? ParamsFreshness::Current : ParamsFreshness::Stale;
    return d;
  }
  const FitterUpdate& m = *current_;
  const ParamsUpdate& fu = m.update;
  // Unmapped parameters are anchored at this boundary (so a late-started fusion has them).
  const std::int64_t anchor = current_local_ ? static_cast<std::int64_t>(*current_local_) : static_cast<std::int64_t>(b);
  d.mapped = current_local_.has_value();
  d.lag_samples = static_cast<std::int64_t>(b) - anchor;
  const bool fresh = (d.mapped && d.lag_samples <= limit) || waiting_ahead;
  const bool is_new = !any_adopted_ || m.session != adopted_session_ || fu.boundary_index != adopted_boundary_;
  if (take && is_new && fu.has_params) {
    if (!any_adopted_ || m.session != adopted_session_) {
      version_offset_ = last_local_version_;
      d.new_session = any_adopted_;
      adopted_session_ = m.session;
    }
    adopted_boundary_ = fu.boundary_index;
    ParamsUpdate u = fu;
    // Fitter index i lies (boundary_sample - i) samples before the boundary sample: the same
    // distance before it locally (exact unless samples were lost inside the fitted span).
    const auto to_local = [&](std::int64_t i) {
      return std::max<std::int64_t>(anchor - (static_cast<std::int64_t>(fu.boundary_sample) - i), 0);
    };
    u.version += version_offset_;
    u.boundary_sample = b;
    if (u.slip_sample >= 0) u.slip_sample = to_local(u.slip_sample);
    u.fit_first_sample = static_cast<std::uint64_t>(to_local(static_cast<std::int64_t>(fu.fit_first_sample)));
    u.fit_last_sample = static_cast<std::uint64_t>(to_local(static_cast<std::int64_t>(fu.fit_last_sample)));
    last_local_version_ = std::max(last_local_version_, u.version);
    any_adopted_ = true;
    d.adopt = u;
  }
  // Stale: the fitter's newest boundary is old, or the parameters in use come from a fitter
  // that has gone (its successor has no parameters yet).
  const bool stale = !fresh || (any_adopted_ && m.session != adopted_session_);
  d.freshness = stale ? ParamsFreshness::Stale : ParamsFreshness::Current;
  return d;
}

}  // namespace jointflow
