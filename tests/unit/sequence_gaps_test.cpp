// SequenceGaps (services/common/include/jointflow/svc/sequence_gaps.hpp): the per-key loss
// accounting of the fitter, the fusion and jointflow-record. Header-only and DDS-free, hence the
// relative include (unit tests link only jointflow_core).
#include <gtest/gtest.h>

#include <random>

#include "../../services/common/include/jointflow/svc/sequence_gaps.hpp"

using jointflow::svc::SequenceGaps;

TEST(SequenceGaps, LateJoinIsNotALoss) {
  SequenceGaps g;
  const auto o = g.observe("thigh", 5000);
  EXPECT_EQ(o.kind, SequenceGaps::Kind::First);
  EXPECT_EQ(g.observe("thigh", 5001).kind, SequenceGaps::Kind::InOrder);
  EXPECT_EQ(g.total_missing(), 0u);
}

TEST(SequenceGaps, GapReportsExpectedGotAndCount) {
  SequenceGaps g;
  g.observe("thigh", 0);
  g.observe("thigh", 1);
  const auto o = g.observe("thigh", 5);
  EXPECT_EQ(o.kind, SequenceGaps::Kind::Gap);
  EXPECT_EQ(o.expected, 2u);
  EXPECT_EQ(o.got, 5u);
  EXPECT_EQ(o.missing, 3u);
  EXPECT_EQ(g.observe("thigh", 6).kind, SequenceGaps::Kind::InOrder);
  EXPECT_EQ(g.missing("thigh"), 3u);
}

TEST(SequenceGaps, KeysAreIndependent) {
  SequenceGaps g;
  g.observe("thigh", 0);
  g.observe("shank", 0);
  g.observe("thigh", 1);
  g.observe("shank", 3);  // shank lost 1 and 2
  g.observe("thigh", 2);
  EXPECT_EQ(g.missing("thigh"), 0u);
  EXPECT_EQ(g.missing("shank"), 2u);
  EXPECT_EQ(g.missing("never-seen"), 0u);
  EXPECT_EQ(g.total_missing(), 2u);
}

TEST(SequenceGaps, RestartedPublisherRebaselines) {
  SequenceGaps g;
  for (std::uint64_t s = 0; s < 10; ++s) g.observe("thigh", s);
  const auto o = g.observe("thigh", 0);  // the gateway restarted
  EXPECT_EQ(o.kind, SequenceGaps::Kind::Repeat);
  EXPECT_EQ(o.expected, 10u);
  EXPECT_EQ(g.observe("thigh", 1).kind, SequenceGaps::Kind::InOrder);
  EXPECT_EQ(g.total_missing(), 0u);
}

// Property: drop a random subset of a stream (never the first sample); the count of missing equals
// the number dropped, whatever the pattern.
TEST(SequenceGaps, CountsExactlyWhatWasDropped) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    SequenceGaps g;
    std::bernoulli_distribution drop(0.02 + 0.3 * (trial % 5) / 4.0);
    std::uint64_t dropped = 0;
    const std::uint64_t n = 1000 + 97 * std::uint64_t(trial);
    std::uint64_t last_kept = 0;
    for (std::uint64_t s = 0; s < n; ++s) {
      if (s > 0 && drop(rng)) {
        ++dropped;
        continue;
      }
      g.observe("k", s);
      last_kept = s;
    }
    // Trailing drops are invisible until a later sample arrives: count only up to the last kept.
    const std::uint64_t trailing = n - 1 - last_kept;
    EXPECT_EQ(g.total_missing(), dropped - trailing) << "trial " << trial;
  }
}
