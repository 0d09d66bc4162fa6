#pragma once
// One cell of the s_w x order sweep (paper Figs. 5-7) and its CSV form, shared by
// `jointflow-eval sweep` (writes) and `jointflow-eval plot heatmap` (reads).
#include <cstddef>
#include <string>
#include <vector>

#include "jointflow/status.hpp"

namespace jointflow::evaltool {

struct SweepCell {
  int window = 0;              // s_w, samples per window
  int order = 0;               // EKF iterations per window
  double cost_j_rad_s = 0;     // rad/s, mean cost_j over Window-kind updates with parameters
  double cost_o_m_s2 = 0;      // m/s^2, mean cost_o over the same updates
  double pearson_r = 0;        // estimate vs sign * ref_deg, after exclusion
  double rmse_deg = 0;         // deg, offset removed
  double offset_deg = 0;       // deg, the removed offset
  int sign = 1;                // +1 / -1 applied to the reference
  std::size_t windows = 0;     // Window-kind updates
  std::size_t fitted = 0;      // of which status Fitted or SlipRefit
  double runtime_s = 0;        // s, wall time of the pipeline run
  std::string error;           // non-empty when the cell could not be evaluated
};

// Header: window,order,cost_j_rad_s,cost_o_m_s2,pearson_r,rmse_deg,offset_deg,sign,windows,fitted,runtime_s,error
std::string sweep_csv(const std::vector<SweepCell>& cells);
Result<std::vector<SweepCell>> load_sweep_csv(const std::string& path);

}  // namespace jointflow::evaltool
