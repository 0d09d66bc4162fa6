#pragma once
// The data's sample rate, taken from the time stamps of a stream's first samples, and the
// defaults that are durations turned into sample counts at that rate.
//
// Why the first samples: the fitter and the fusion run in different processes (the services) or
// side by side (jointflow-offline, core::Pipeline), and both see the same stream from its first
// sample. Each measures the rate on its own from the same first kProbeSamples time stamps, so
// both derive the same window, check grid and history without any message between them, and
// lockstep stays bit-identical to offline. The rate is fixed once measured: a later change of rate
// does not move the grid (a stream that changes rate is a new stream).
#include <array>
#include <cstddef>

namespace jointflow {

// Samples whose time stamps give the rate (their kProbeSamples - 1 intervals). Every
// rate-derived boundary grid has at least this many samples per block, so the first boundary
// always comes after the rate is known.
inline constexpr int kRateProbeSamples = 8;
// Hz, assumed when the first time stamps say nothing (fewer than two samples, or no positive
// interval); the paper's rate.
inline constexpr double kFallbackRateHz = 100.0;
// Hz, the range a measured rate is clamped to (a stream outside it is mis-stamped).
inline constexpr double kMinRateHz = 1.0;
inline constexpr double kMaxRateHz = 100000.0;

// Median of the positive intervals of t[0..n-1] as a rate in Hz, clamped to [kMinRateHz,
// kMaxRateHz]; kFallbackRateHz when there is no positive interval. The median ignores a minority
// of repaired or jittered stamps.
double rate_from_timestamps(const double* t, std::size_t n);

class RateProbe {
 public:
  // Feeds the time stamp (s) of the next sample; ignored once the rate is known.
  void push(double t);
  bool ready() const { return done_; }
  // Ends the probe with what it has (a stream shorter than kRateProbeSamples).
  void finish();
  double rate_hz() const { return rate_; }  // valid when ready()

 private:
  std::array<double, kRateProbeSamples> t_{};
  std::size_t n_ = 0;
  bool done_ = false;
  double rate_ = kFallbackRateHz;
};

// n seconds at rate_hz in whole samples (rounded), at least `min_samples`.
int samples_for(double seconds, double rate_hz, int min_samples);

}  // namespace jointflow
