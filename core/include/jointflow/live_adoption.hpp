#pragma once
// Live adoption of a fitter's parameters by a fusion that runs on its own (jointflow-fusion in
// live mode): which update to adopt at a local boundary, mapped onto the fusion's own sample
// indices, and whether the parameters in use are current (ParamsFreshness, angle_status.hpp).
// DDS-free so it can be tested without processes.
//
// The fitter and the fusion count samples independently: a fitter that was stopped (SIGSTOP)
// loses samples the fusion has, a restarted fitter starts from 0, a restarted gateway restarts
// its sequence numbers. So a fitter's sample index cannot be turned into a fusion index by an
// offset fixed at start. Each update names its boundary sample by identity instead (the gateway
// timestamp of its proximal sample, JointParameters.boundary_timestamp_ns); the fusion remembers
// the identities of its recent samples and finds that sample among them (the newest match: a
// restarted gateway repeats timestamps, and the newest run is the one both see now).
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>

#include "jointflow/angle_status.hpp"
#include "jointflow/params_update.hpp"

namespace jointflow {

// One update as a live fitter sends it (one JointParameters sample on jointflow/params).
struct FitterUpdate {
  std::uint64_t session = 0;              // random per fitter start
  std::int64_t boundary_timestamp_ns = 0; // identity of the boundary sample (gateway clock)
  ParamsUpdate update;                    // sample indices counted by the fitter
};

struct LiveAdoptionParams {
  std::uint64_t check_every = 25;           // samples per boundary of the fusion's grid (>= 1)
  std::uint64_t stale_after_boundaries = 8; // Stale when the newest update is older than this many
  std::size_t identity_window = 2048;       // samples whose identity is remembered (>= the stale
                                            // limit; the fusion history is a good value)
};

struct AdoptionDecision {
  std::optional<ParamsUpdate> adopt;  // mapped onto local indices, version monotonic; or nothing new
  // Whether the parameters in use are current, for the angles from here on (an input of the
  // status model, angle_status.hpp: Stale makes them AngleStatus::Stale).
  ParamsFreshness freshness = ParamsFreshness::Stale;
  bool new_session = false;           // `adopt` comes from another fitter session than the last
  bool mapped = false;                // the boundary sample of the newest update was found locally
  std::int64_t lag_samples = 0;       // local boundary - local index of that sample (if mapped)
};

class LiveAdoption {
 public:
  explicit LiveAdoption(const LiveAdoptionParams& p);
  // The boundary grid and the identity window, once known (when the grid is a duration, only
  // after the stream's rate has been measured; no boundary falls before that).
  void set_grid(std::uint64_t check_every, std::size_t identity_window);

  // Every paired sample the fusion pushes, in order: its local index and identity.
  void sample(std::uint64_t index, std::int64_t timestamp_ns);
  // Each update received for this joint, in order of arrival.
  void receive(const FitterUpdate& u);
  // At the local boundary that ended with sample `b` (right after that sample's output).
  AdoptionDecision at_boundary(std::uint64_t b);

  bool any_adopted() const { return any_adopted_; }
  std::uint64_t last_version() const { return last_local_version_; }

 private:
  struct Seen {
    std::int64_t timestamp_ns;
    std::uint64_t index;
  };
  struct Pending {
    FitterUpdate u;
    std::uint64_t boundaries_waited = 0;  // local boundaries it has been ahead of this fusion
  };
  std::optional<std::uint64_t> find(std::int64_t timestamp_ns) const;
  bool ahead(const FitterUpdate& u) const;

  LiveAdoptionParams p_;
  std::deque<Seen> seen_;                // identities of the last identity_window samples
  std::deque<Pending> pending_;          // received, not yet taken; oldest first
  // The update taken last (the fitter's state as this fusion knows it) and where its boundary
  // sample is locally (none: not found among the recent samples).
  std::optional<FitterUpdate> current_;
  std::optional<std::uint64_t> current_local_;
  bool any_adopted_ = false;
  std::uint64_t adopted_session_ = 0;
  std::uint64_t adopted_boundary_ = 0;
  std::uint64_t version_offset_ = 0;     // keeps versions monotonic across fitter sessions
  std::uint64_t last_local_version_ = 0;
};

}  // namespace jointflow
