// Updates waiting for their boundary's output, and the end of a fusion's stream
// (jointflow/pending_updates.hpp), which core::Pipeline and the fusion service share.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "jointflow/pending_updates.hpp"
#include "jointflow/pipeline.hpp"
#include "jointflow/sim/simulate.hpp"

namespace jf = jointflow;

namespace {
jf::ParamsUpdate update_at(std::uint64_t boundary_sample, std::uint64_t version) {
  jf::ParamsUpdate u;
  u.boundary_sample = boundary_sample;
  u.version = version;
  return u;
}
std::vector<jf::ImuPairSample> gait(std::size_t n) {
  jf::sim::SimParams sp;
  sp.duration_s = 30.0;
  auto r = jf::sim::simulate(sp);
  EXPECT_TRUE(r.is_ok()) << r.status().message();
  auto s = std::move(r).value().samples;
  s.resize(std::min(n, s.size()));
  return s;
}
}  // namespace

TEST(PendingUpdates, DeliversOnlyTheUpdatesWhoseBoundaryHasBeenOutput) {
  jf::PendingUpdates q;
  q.push(update_at(24, 1));
  q.push(update_at(49, 2));
  q.push(update_at(74, 3));
  std::vector<std::uint64_t> got;
  const auto record = [&](const jf::ParamsUpdate& u) { got.push_back(u.boundary_sample); };
  EXPECT_EQ(q.deliver_due(23, record), 0u);
  EXPECT_TRUE(got.empty());
  EXPECT_EQ(q.deliver_due(24, record), 1u);
  EXPECT_EQ(got, (std::vector<std::uint64_t>{24}));
  EXPECT_EQ(q.deliver_due(60, record), 1u);  // 49 is due, 74 not yet
  EXPECT_EQ(got, (std::vector<std::uint64_t>{24, 49}));
  ASSERT_EQ(q.size(), 1u);
  EXPECT_EQ(q.front().boundary_sample, 74u);
  EXPECT_EQ(q.deliver_all(record), 1u);
  EXPECT_EQ(got, (std::vector<std::uint64_t>{24, 49, 74}));
  EXPECT_TRUE(q.empty());
}

// The stream ends one sample after a boundary (samples 0..1000 at 100 Hz, boundary at 999): the
// fitter's update of that boundary comes from its finish() (its look-ahead never came), and must
// apply between the fusion's last two outputs, exactly as while the stream runs (adopted right
// after the boundary's own output), so that the last angle carries its version.
TEST(FinishFusion, EachUpdateRightAfterTheOutputOfItsBoundary) {
  const auto samples = gait(25 * 40 + 1);
  ASSERT_EQ(samples.size(), 1001u);
  jf::ParameterFitter fitter{jf::FitterParams{}, {}};
  jf::AngleFusion fusion{jf::FusionParams{}, {}};
  std::vector<std::string> events;
  for (const auto& s : samples) {
    if (auto out = fusion.push(s)) events.push_back("out " + std::to_string(out->index));
    if (auto u = fitter.push(s)) {
      events.push_back("update " + std::to_string(u->boundary_sample));
      fusion.adopt(*u);
    }
  }
  EXPECT_EQ(events.back(), "out 998");
  jf::PendingUpdates pending;
  for (auto& u : fitter.finish()) pending.push(u);
  ASSERT_EQ(pending.size(), 1u);
  ASSERT_EQ(pending.front().boundary_sample, 999u);
  const std::uint64_t last_version = pending.front().version;
  ASSERT_GT(last_version, 0u);  // 10 s of gait have been fitted
  std::vector<std::uint64_t> versions;
  jf::finish_fusion(
      fusion, pending,
      [&](const jf::AngleOutput& o) {
        events.push_back("out " + std::to_string(o.index));
        versions.push_back(o.params_version);
      },
      [&](const jf::ParamsUpdate& u) {
        events.push_back("update " + std::to_string(u.boundary_sample));
        fusion.adopt(u);
      });
  const std::vector<std::string> tail(events.end() - 4, events.end());
  EXPECT_EQ(tail, (std::vector<std::string>{"out 998", "out 999", "update 999", "out 1000"}));
  EXPECT_TRUE(pending.empty());
  // Over the whole run, in the stream and at its end alike: each update follows its own output.
  std::size_t n_updates = 0;
  for (std::size_t i = 0; i < events.size(); ++i) {
    if (events[i].rfind("update ", 0) != 0) continue;
    ++n_updates;
    ASSERT_GT(i, 0u);
    EXPECT_EQ(events[i - 1], "out " + events[i].substr(7)) << i;
  }
  EXPECT_EQ(n_updates, 40u);
  ASSERT_EQ(versions.size(), 2u);
  EXPECT_EQ(versions[1], last_version);  // the last angle was made with the last update
}

// An update whose boundary is never output (the stream's outputs end before it) is still
// adopted, after the last output, so the parameters the run ends with are the fitter's last.
TEST(FinishFusion, UpdatesBeyondTheLastOutputAreAdoptedAtTheEnd) {
  const auto samples = gait(300);
  jf::AngleFusion fusion{jf::FusionParams{}, {}};
  for (const auto& s : samples) (void)fusion.push(s);
  jf::PendingUpdates pending;
  pending.push(update_at(5000, 7));
  std::vector<std::string> events;
  jf::finish_fusion(
      fusion, pending, [&](const jf::AngleOutput& o) { events.push_back("out " + std::to_string(o.index)); },
      [&](const jf::ParamsUpdate& u) { events.push_back("update " + std::to_string(u.boundary_sample)); });
  EXPECT_EQ(events, (std::vector<std::string>{"out 298", "out 299", "update 5000"}));
}

// A re-zero whose sample never comes is answered (rejected) at the end of the stream.
TEST(FinishFusion, RejectsTheRezerosNeverReached) {
  const auto samples = gait(300);
  jf::AngleFusion fusion{jf::FusionParams{}, {}};
  for (const auto& s : samples) (void)fusion.push(s);
  jf::ZeroCommand c;
  c.apply_index = 100000;
  ASSERT_TRUE(fusion.request_zero(c).is_ok());
  jf::PendingUpdates none;
  jf::finish_fusion(fusion, none, [](const jf::AngleOutput&) {}, [](const jf::ParamsUpdate&) {});
  const auto outcomes = fusion.take_command_outcomes();
  ASSERT_EQ(outcomes.size(), 1u);
  EXPECT_FALSE(outcomes[0].applied);
}
