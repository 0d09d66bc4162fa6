#pragma once
// Deterministic random numbers for the simulator. std::normal_distribution and friends are
// implementation-defined, so the same seed could give different data on another standard
// library; these are defined here bit for bit on top of std::mt19937_64 (whose sequence the
// standard fixes).
#include <cstdint>
#include <random>

#include "jointflow/types.hpp"

namespace jointflow::sim {

class Rng {
 public:
  // stream separates independent uses of one seed (mounting, noise, ...) so that changing, say,
  // the noise level does not change the mounting drawn for the same seed.
  Rng(std::uint64_t seed, std::uint64_t stream) : gen_(mix(seed ^ mix(stream + 0x9E37ULL))) {}

  double uniform() { return static_cast<double>(gen_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  double normal();  // standard normal, Box-Muller (no cached second value)
  Vec3 normal3() {
    const double x = normal(), y = normal(), z = normal();
    return {x, y, z};
  }
  Mat3 rotation();  // uniform over SO(3) (Shoemake's uniform unit quaternion)

 private:
  static std::uint64_t mix(std::uint64_t z) {  // splitmix64 finaliser
    z += 0x9E3779B97F4A7C15ULL;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  std::mt19937_64 gen_;
};

}  // namespace jointflow::sim
