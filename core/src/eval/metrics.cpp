// Offset-removed RMSE, correlation and error extremes (see metrics.hpp).
#include "jointflow/eval/metrics.hpp"

#include <cmath>

namespace jointflow::eval {

OffsetFit fit_offset(const AlignedPair& p, int sign) {
  OffsetFit f;
  f.sign = sign < 0 ? -1 : 1;
  const std::size_t n = p.size();
  if (n == 0) return f;
  // Two passes: the mean first, then the spread about it (numerically safer than sum of squares).
  long double sum = 0.0L;
  for (std::size_t k = 0; k < n; ++k) sum += p.est[k] - f.sign * p.ref[k];
  f.offset_deg = static_cast<double>(sum / static_cast<long double>(n));
  long double ss = 0.0L;
  for (std::size_t k = 0; k < n; ++k) {
    const double e = p.est[k] - (f.sign * p.ref[k] + f.offset_deg);
    ss += static_cast<long double>(e) * e;
  }
  f.rmse_deg = std::sqrt(static_cast<double>(ss / static_cast<long double>(n)));
  return f;
}

OffsetFit fit_offset_best_sign(const AlignedPair& p, bool allow_sign_flip) {
  const OffsetFit plus = fit_offset(p, +1);
  if (!allow_sign_flip) return plus;
  const OffsetFit minus = fit_offset(p, -1);
  return (minus.rmse_deg < plus.rmse_deg) ? minus : plus;
}

std::vector<double> errors(const AlignedPair& p, const OffsetFit& f) {
  std::vector<double> e(p.size());
  for (std::size_t k = 0; k < p.size(); ++k) e[k] = p.est[k] - (f.sign * p.ref[k] + f.offset_deg);
  return e;
}

double pearson_r(const std::vector<double>& a, const std::vector<double>& b) {
  const std::size_t n = std::min(a.size(), b.size());
  if (n < 2) return kNaN;
  long double ma = 0.0L, mb = 0.0L;
  for (std::size_t k = 0; k < n; ++k) {
    ma += a[k];
    mb += b[k];
  }
  ma /= static_cast<long double>(n);
  mb /= static_cast<long double>(n);
  long double sab = 0.0L, saa = 0.0L, sbb = 0.0L;
  for (std::size_t k = 0; k < n; ++k) {
    const long double da = a[k] - ma, db = b[k] - mb;
    sab += da * db;
    saa += da * da;
    sbb += db * db;
  }
  if (saa <= 0.0L || sbb <= 0.0L) return kNaN;
  return static_cast<double>(sab / std::sqrt(saa * sbb));
}

double rms(const std::vector<double>& v) {
  if (v.empty()) return kNaN;
  long double ss = 0.0L;
  for (double x : v) ss += static_cast<long double>(x) * x;
  return std::sqrt(static_cast<double>(ss / static_cast<long double>(v.size())));
}

double absolute_rmse(const AlignedPair& p, int sign) {
  const int s = sign < 0 ? -1 : 1;
  std::vector<double> e(p.size());
  for (std::size_t k = 0; k < p.size(); ++k) e[k] = p.est[k] - s * p.ref[k];
  return rms(e);
}

MaxError max_abs_error(const std::vector<double>& t, const std::vector<double>& e) {
  MaxError m;
  const std::size_t n = std::min(t.size(), e.size());
  for (std::size_t k = 0; k < n; ++k) {
    const double a = std::fabs(e[k]);
    if (!std::isfinite(a)) continue;
    if (!std::isfinite(m.abs_deg) || a > m.abs_deg) {
      m.abs_deg = a;
      m.t_s = t[k];
      m.index = k;
    }
  }
  return m;
}

}  // namespace jointflow::eval
