#pragma once
// Scalar complementary Kalman filter (paper Algorithm 1): state = error between the accelerometer
// angle and the gyroscope angle, A = B = H = 1.
namespace jointflow {

class ComplementaryFilter {
 public:
  ComplementaryFilter(double q = 5e-6, double r = 0.2, double p0 = 1.0) : q_(q), r_(r), p_(p0) {}
  // One predict/correct step with measurement z = alpha_acc - alpha_gyro. Returns the estimate.
  double update(double z) { return update(z, r_); }
  // Same, with the measurement noise of this step.
  double update(double z, double r) { return update(z, r, q_); }
  // Same, with the process noise of this step too (a step of another length than the nominal).
  double update(double z, double r, double q) {
    p_ += q;                        // predict (x stays)
    const double k = p_ / (p_ + r);
    gain_ = k;
    x_ += k * (z - x_);
    p_ = (1.0 - k) * p_;
    return x_;
  }
  // Predict only (no measurement this step): the variance grows by Q.
  double predict() { return predict(q_); }
  double predict(double q) {
    p_ += q;
    return x_;
  }
  double estimate() const { return x_; }
  double variance() const { return p_; }
  double gain() const { return gain_; }  // the Kalman gain of the last correction
  void set_estimate(double x) { x_ = x; }
  void shift(double dx) { x_ += dx; }

 private:
  double q_, r_, p_;
  double x_ = 0.0;
  double gain_ = 0.0;
};

}  // namespace jointflow
