#pragma once
// A bounded history of derived samples, addressed by absolute stream index.
#include <cstdint>
#include <vector>

#include "jointflow/gyro_derivative.hpp"

namespace jointflow {

class SampleWindow {
 public:
  explicit SampleWindow(std::size_t capacity) : ring_(capacity) {}
  void append(const DerivedSample& d) { ring_[d.index % ring_.size()] = d; total_ = d.index + 1; }
  std::uint64_t size_total() const { return total_; }           // samples appended ever
  std::uint64_t first_available() const { return total_ > ring_.size() ? total_ - ring_.size() : 0; }
  const DerivedSample& at(std::uint64_t index) const { return ring_[index % ring_.size()]; }
  std::size_t capacity() const { return ring_.size(); }

 private:
  std::vector<DerivedSample> ring_;
  std::uint64_t total_ = 0;
};

}  // namespace jointflow
