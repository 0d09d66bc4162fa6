// Deterministic normal and rotation draws for the simulator (see sim/rng.hpp).
#include "jointflow/sim/rng.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace jointflow::sim {

double Rng::normal() {
  // 1 - uniform() is in (0, 1], so the log is finite.
  const double u1 = 1.0 - uniform();
  const double u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

Mat3 Rng::rotation() {
  const double u1 = uniform(), u2 = uniform(), u3 = uniform();
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  const Eigen::Quaterniond q(a * std::sin(2.0 * M_PI * u2), a * std::cos(2.0 * M_PI * u2),
                             b * std::sin(2.0 * M_PI * u3), b * std::cos(2.0 * M_PI * u3));
  return q.normalized().toRotationMatrix();
}

}  // namespace jointflow::sim
