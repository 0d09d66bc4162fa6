#include "reference_check.hpp"

#include <cmath>
#include <cstdio>

#include "jointflow/eval/metrics.hpp"
#include "jointflow/eval/series.hpp"

namespace jointflow::offline {

std::string reference_summary(const std::vector<double>& t, const std::vector<double>& est_deg,
                              const std::vector<double>& ref_deg) {
  // Same time stamps already: keep the rows where both are finite.
  eval::AlignedPair p;
  for (std::size_t i = 0; i < t.size() && i < est_deg.size() && i < ref_deg.size(); ++i) {
    if (!std::isfinite(est_deg[i]) || !std::isfinite(ref_deg[i])) continue;
    p.t.push_back(t[i]);
    p.est.push_back(est_deg[i]);
    p.ref.push_back(ref_deg[i]);
  }
  if (p.size() < 2) return "";
  const eval::OffsetFit f = eval::fit_offset_best_sign(p, true);
  const double r = eval::pearson_r(p.est, p.ref);
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "jointflow-offline: vs ref_deg over %zu rows: RMSE %.3f deg after removing an "
                "offset of %.3f deg (reference sign %+d), Pearson r %.4f",
                p.size(), f.rmse_deg, f.offset_deg, f.sign, f.sign * r);
  return buf;
}

}  // namespace jointflow::offline
