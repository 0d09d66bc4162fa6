#pragma once
// A quick accuracy line for recordings that carry ref_deg: offset-removed RMSE (either sign, as
// the reference's zero and sign follow the reference system) and Pearson r. The full evaluation
// is jointflow-eval's job; this only tells the user at a glance whether the run went well.
#include <string>
#include <vector>

namespace jointflow::offline {

// est_deg and ref_deg are per input row (NaN where absent); t in s. Empty string when no row
// has both values.
std::string reference_summary(const std::vector<double>& t, const std::vector<double>& est_deg,
                              const std::vector<double>& ref_deg);

}  // namespace jointflow::offline
