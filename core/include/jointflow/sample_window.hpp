#pragma once
// A bounded history of derived samples, addressed by absolute stream index.
//
// The ring's memory is allocated in blocks of kBlock samples when a block is first written, not
// all at construction. A live fusion sizes its history once the stream's rate is known (20 s at
// 1 kHz: 20,000 samples, 4 MB per joint); allocating and touching that at once stalled a 16-joint
// fusion for ~0.3 s at its first samples on this kind of VM, where each first touch of a page is a
// costly fault (perf: `size_history` and the kernel's page clearing were 44 % of the fusion's CPU
// in those seconds), and every angle of that time came out 0.1-0.5 s late (services_throughput,
// 32 sensors: p99 165 ms over a 10-s run, all of it in the first 0.5 s). Blocks spread that cost
// over the time the history takes to fill.
#include <algorithm>
#include <cstdint>
#include <memory>
#include <vector>

#include "jointflow/gyro_derivative.hpp"

namespace jointflow {

class SampleWindow {
 public:
  explicit SampleWindow(std::size_t capacity)
      : capacity_(capacity), blocks_((capacity + kBlock - 1) / kBlock) {}
  SampleWindow(const SampleWindow& o) : capacity_(o.capacity_), blocks_(o.blocks_.size()), total_(o.total_) {
    for (std::size_t b = 0; b < blocks_.size(); ++b)
      if (o.blocks_[b]) {
        blocks_[b] = std::make_unique<DerivedSample[]>(kBlock);
        std::copy(o.blocks_[b].get(), o.blocks_[b].get() + kBlock, blocks_[b].get());
      }
  }
  SampleWindow& operator=(const SampleWindow& o) {
    if (this != &o) *this = SampleWindow(o);
    return *this;
  }
  SampleWindow(SampleWindow&&) noexcept = default;
  SampleWindow& operator=(SampleWindow&&) noexcept = default;

  void append(const DerivedSample& d) {
    slot(d.index % capacity_) = d;
    total_ = d.index + 1;
  }
  std::uint64_t size_total() const { return total_; }           // samples appended ever
  std::uint64_t first_available() const { return total_ > capacity_ ? total_ - capacity_ : 0; }
  // A slot never written reads as a default sample (as the former fully allocated ring did).
  const DerivedSample& at(std::uint64_t index) const {
    const std::size_t i = static_cast<std::size_t>(index % capacity_);
    const auto& block = blocks_[i / kBlock];
    return block ? block[i % kBlock] : empty();
  }
  std::size_t capacity() const { return capacity_; }
  // Allocates the block the next kBlock samples will need, if it is not there yet; true if it
  // did. A caller with idle time (the fusion service, between passes) calls it so that the page
  // faults of a new block fall there and not into the pass that writes its first sample: with
  // many joints at one rate every history crossed into a new block in the same pass, 3-5 ms of
  // page faults every 256 samples while the histories fill (docs/SERVICES-BENCH.md, "The
  // boundary tail"). append() still allocates by itself when nobody prepared the block.
  bool prepare_ahead() {
    auto& block = blocks_[((total_ + kBlock) % capacity_) / kBlock];
    if (block) return false;
    block = std::make_unique<DerivedSample[]>(kBlock);
    return true;
  }

 private:
  static constexpr std::size_t kBlock = 256;  // samples per block (~53 KB)
  static const DerivedSample& empty() {
    static const DerivedSample e{};
    return e;
  }
  DerivedSample& slot(std::size_t i) {
    auto& block = blocks_[i / kBlock];
    if (!block) block = std::make_unique<DerivedSample[]>(kBlock);
    return block[i % kBlock];
  }

  std::size_t capacity_;
  std::vector<std::unique_ptr<DerivedSample[]>> blocks_;
  std::uint64_t total_ = 0;
};

}  // namespace jointflow
