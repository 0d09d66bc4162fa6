#pragma once
// Moving RMS error and recovery time after an event (for example a sensor slip, paper Fig. 8).
// DDS-free, STL only.
#include <cstddef>
#include <vector>

#include "jointflow/eval/metrics.hpp"

namespace jointflow::eval {

// Trailing moving RMS of an error series: out[k] = RMS of e(i) over the samples with
// t(i) in (t(k) - window_s, t(k)]. Time-based, so uneven sampling and gaps are handled; the first
// samples use whatever history exists (at least sample k itself). Same unit as e (deg).
// A trailing window is used so that "the RMS is below the threshold at t" only depends on data
// up to t, i.e. a recovery is reported when the past window_s seconds were all good.
std::vector<double> moving_rms(const std::vector<double>& t, const std::vector<double>& e,
                               double window_s = 1.0);

struct Recovery {
  double event_t_s = kNaN;      // s, the event time as given
  bool recovered = false;       // false when the moving RMS is still above threshold at the end
                                // of the span (or the span has no samples)
  double recovered_t_s = kNaN;  // s, first sample time from which the RMS stays below threshold
  double recovery_s = kNaN;     // s, recovered_t_s - event_t_s
  double peak_rms_deg = kNaN;   // deg, largest moving RMS inside the span
  double span_end_t_s = kNaN;   // s, the end of the span examined (next event or last sample)
};

// Recovery time after each event. For event i the span is the samples with
// event_i < t < event_{i+1} (or up to the last sample for the last event); events are sorted
// first. The recovery time is the first sample time in the span from which moving_rms stays
// strictly below threshold_deg until the end of the span, minus the event time. If the RMS is
// never at or above the threshold in the span, the recovery is the first sample after the event.
std::vector<Recovery> recovery_times(const std::vector<double>& t,
                                     const std::vector<double>& moving_rms_deg,
                                     std::vector<double> events_s, double threshold_deg);

}  // namespace jointflow::eval
