// LiveAdoption: the live fusion's choice of parameters and its staleness (issue 9, section 2).
#include "jointflow/live_adoption.hpp"

#include <gtest/gtest.h>

using namespace jointflow;

namespace {

constexpr std::int64_t kDt = 10'000'000;  // 100 Hz, ns

LiveAdoptionParams params() {
  LiveAdoptionParams p;
  p.check_every = 25;
  p.stale_after_boundaries = 8;
  p.identity_window = 2048;
  return p;
}

// An update of a fitter whose boundary is its own sample `fitter_sample`, which is the sample
// stamped `ts` at the gateway.
FitterUpdate update(std::uint64_t session, std::uint64_t boundary_index, std::uint64_t fitter_sample,
                    std::int64_t ts, std::uint64_t version, bool has_params = true) {
  FitterUpdate u;
  u.session = session;
  u.boundary_timestamp_ns = ts;
  u.update.boundary_index = boundary_index;
  u.update.boundary_sample = fitter_sample;
  u.update.version = version;
  u.update.has_params = has_params;
  u.update.status = has_params ? FitStatus::Fitted : FitStatus::Initialising;
  u.update.fit_first_sample = fitter_sample >= 49 ? fitter_sample - 49 : 0;
  u.update.fit_last_sample = fitter_sample;
  return u;
}

// Pushes local samples [from, to) stamped ts0 + (i - from) * kDt.
void push(LiveAdoption& a, std::uint64_t from, std::uint64_t to, std::int64_t ts0) {
  for (std::uint64_t i = from; i < to; ++i) a.sample(i, ts0 + static_cast<std::int64_t>(i - from) * kDt);
}

}  // namespace

TEST(LiveAdoption, NoFitterIsStale) {
  LiveAdoption a(params());
  push(a, 0, 25, 0);
  const auto d = a.at_boundary(24);
  EXPECT_EQ(d.freshness, ParamsFreshness::Stale);
  EXPECT_FALSE(d.adopt);
}

TEST(LiveAdoption, MapsByIdentityWhenTheFitterLostSamples) {
  // The fitter was stopped and lost 500 samples the fusion has: its sample 99 is local 599.
  LiveAdoption a(params());
  push(a, 0, 627, 0);
  a.receive(update(7, 3, 99, 599 * kDt, 4));
  const auto d = a.at_boundary(624);
  ASSERT_TRUE(d.adopt);
  EXPECT_TRUE(d.mapped);
  EXPECT_EQ(d.lag_samples, 25);
  EXPECT_EQ(d.freshness, ParamsFreshness::Current);
  EXPECT_EQ(d.adopt->boundary_sample, 624u);
  EXPECT_EQ(d.adopt->fit_last_sample, 599u);
  EXPECT_EQ(d.adopt->fit_first_sample, 550u);
  EXPECT_EQ(d.adopt->version, 4u);
}

TEST(LiveAdoption, StaleWhenTheNewestUpdateIsOlderThanTheLimit) {
  LiveAdoption a(params());
  push(a, 0, 102, 0);
  a.receive(update(7, 3, 99, 99 * kDt, 1));
  EXPECT_EQ(a.at_boundary(99).freshness, ParamsFreshness::Current);
  // No further update: fresh while the lag is <= 8 boundaries (200 samples), stale after.
  push(a, 102, 402, 102 * kDt);
  EXPECT_EQ(a.at_boundary(299).freshness, ParamsFreshness::Current);
  EXPECT_EQ(a.at_boundary(324).freshness, ParamsFreshness::Stale);
  // A new update brings it back at once.
  a.receive(update(7, 13, 324, 324 * kDt, 2));
  const auto d = a.at_boundary(349);
  EXPECT_EQ(d.freshness, ParamsFreshness::Current);
  ASSERT_TRUE(d.adopt);
  EXPECT_EQ(d.adopt->version, 2u);
}

TEST(LiveAdoption, GatewayRestartThenFitterRestartTracksAgain) {
  // Gateway run 1: local 0..999 stamped from 0. Run 2 restarts the clock: local 1000.. from 0.
  LiveAdoption a(params());
  push(a, 0, 1000, 0);
  a.receive(update(1, 39, 974, 974 * kDt, 5));
  EXPECT_EQ(a.at_boundary(974).freshness, ParamsFreshness::Current);
  push(a, 1000, 1300, 0);
  // The restarted fitter's sample 99 is run 2's sample 99 (stamped 99 * kDt), i.e. local 1099;
  // run 1 had the same stamp at local 99, which is not the one meant.
  a.receive(update(2, 3, 99, 99 * kDt, 1));
  const auto d = a.at_boundary(1124);
  ASSERT_TRUE(d.adopt);
  EXPECT_EQ(d.lag_samples, 25);
  EXPECT_EQ(d.freshness, ParamsFreshness::Current);
  EXPECT_TRUE(d.new_session);
  EXPECT_GT(d.adopt->version, 5u) << "versions never go back across sessions";
}

TEST(LiveAdoption, NewSessionWithoutParametersIsStaleAndVersionsStayMonotonic) {
  LiveAdoption a(params());
  push(a, 0, 200, 0);
  a.receive(update(1, 3, 99, 99 * kDt, 3));
  const auto d0 = a.at_boundary(99);
  ASSERT_TRUE(d0.adopt);
  EXPECT_EQ(d0.adopt->version, 3u);
  a.receive(update(2, 0, 24, 124 * kDt, 0, false));  // restarted fitter, no parameters yet
  const auto d1 = a.at_boundary(124);
  EXPECT_FALSE(d1.adopt);
  EXPECT_EQ(d1.freshness, ParamsFreshness::Stale) << "parameters in use come from a fitter that has gone";
  a.receive(update(2, 1, 49, 149 * kDt, 1));
  const auto d2 = a.at_boundary(149);
  ASSERT_TRUE(d2.adopt);
  EXPECT_EQ(d2.freshness, ParamsFreshness::Current);
  EXPECT_EQ(d2.adopt->version, 4u);  // 3 (last in use) + the new session's 1
  a.receive(update(1, 6, 174, 174 * kDt, 4));  // back to the first session (fail-back)
  const auto d3 = a.at_boundary(174);
  ASSERT_TRUE(d3.adopt);
  EXPECT_GT(d3.adopt->version, 4u);
}

TEST(LiveAdoption, FitterAheadIsFreshAndAdoptedOnceTheSampleArrives) {
  LiveAdoption a(params());
  push(a, 0, 100, 0);
  a.receive(update(1, 3, 99, 99 * kDt, 1));
  ASSERT_TRUE(a.at_boundary(99).adopt);
  a.receive(update(1, 5, 149, 149 * kDt, 2));  // this fusion has pushed only up to 124
  push(a, 100, 127, 100 * kDt);
  const auto d = a.at_boundary(124);
  EXPECT_FALSE(d.adopt) << "cannot be placed before its boundary sample arrives";
  EXPECT_EQ(d.freshness, ParamsFreshness::Current);
  push(a, 127, 152, 127 * kDt);
  const auto d2 = a.at_boundary(149);
  ASSERT_TRUE(d2.adopt);
  EXPECT_EQ(d2.adopt->version, 2u);
  EXPECT_EQ(d2.lag_samples, 0);
}

TEST(LiveAdoption, AnUpdateThatNeverArrivesHereDoesNotKeepItFresh) {
  LiveAdoption a(params());
  push(a, 0, 100, 0);
  a.receive(update(1, 3, 99, 99 * kDt, 1));
  ASSERT_TRUE(a.at_boundary(99).adopt);
  a.receive(update(9, 3, 99, 1'000'000 * kDt, 1));  // a timestamp far in this stream's future
  std::uint64_t n = 100;
  bool stale = false;
  for (int k = 0; k < 20 && !stale; ++k) {
    push(a, n, n + 25, static_cast<std::int64_t>(n) * kDt);
    n += 25;
    stale = a.at_boundary(n - 1).freshness == ParamsFreshness::Stale;
  }
  EXPECT_TRUE(stale);
}

TEST(LiveAdoption, ParametersFromBeforeThisFusionAreAdoptedButStale) {
  // A fusion started late gets the fitter's last parameters (TRANSIENT_LOCAL) for a sample it
  // never saw: use them at once, but say they are stale until a boundary it has seen arrives.
  LiveAdoption a(params());
  a.receive(update(1, 30, 749, 749 * kDt, 6));
  push(a, 0, 25, 5000 * kDt);
  const auto d = a.at_boundary(24);
  ASSERT_TRUE(d.adopt);
  EXPECT_FALSE(d.mapped);
  EXPECT_EQ(d.freshness, ParamsFreshness::Stale);
  EXPECT_EQ(d.adopt->version, 6u);
}
