// The boundary grid (jointflow/boundary_grid.hpp): its constants from the fitter's parameters and
// the stream's rate, and that the fitter and a fusion that only sees its own rate (as the fusion
// service does) derive the same grid, on which every update of the fitter falls.
#include <gtest/gtest.h>

#include <optional>

#include "jointflow/boundary_grid.hpp"
#include "jointflow/fitter.hpp"
#include "jointflow/fusion.hpp"
#include "jointflow/sim/simulate.hpp"

namespace jf = jointflow;

TEST(BoundaryGrid, ConstantsOfTheDefaultsAtTheirRate) {
  const jf::FitterParams d;  // 5 s window, 0.25 s check blocks
  const jf::BoundaryGrid g = jf::BoundaryGrid::for_rate(d, 200.0);
  EXPECT_EQ(g.rate_hz(), 200.0);
  EXPECT_EQ(g.check_every(), 50u);
  EXPECT_EQ(g.window(), 1000u);
  EXPECT_EQ(g.hop(), 1000u);
  // A boundary ends with samples 49, 99, ...; a scheduled window with 999, 1999, ...
  EXPECT_FALSE(g.is_boundary(0));
  EXPECT_FALSE(g.is_boundary(48));
  EXPECT_TRUE(g.is_boundary(49));
  EXPECT_FALSE(g.is_boundary(50));
  EXPECT_TRUE(g.is_boundary(99));
  EXPECT_EQ(g.boundary_index(49), 0u);
  EXPECT_EQ(g.boundary_index(999), 19u);
  EXPECT_TRUE(g.is_window(999));
  EXPECT_FALSE(g.is_window(949));
}

TEST(BoundaryGrid, SameConstantsAsTheResolvedParameters) {
  jf::FitterParams hop;
  hop.hop = 333;  // 3 x 3 x 37: the grid is the divisor of the hop nearest to 0.25 s
  for (double rate : {40.0, 100.0, 125.0, 1000.0}) {
    const jf::FitterParams r = jf::resolved_for_rate(hop, rate);
    const jf::BoundaryGrid g = jf::BoundaryGrid::for_rate(hop, rate);
    EXPECT_EQ(g.check_every(), static_cast<std::uint64_t>(r.check_every)) << rate;
    EXPECT_EQ(g.hop(), 333u) << rate;
    EXPECT_EQ(g.window(), static_cast<std::uint64_t>(r.window)) << rate;
    EXPECT_EQ(g.hop() % g.check_every(), 0u) << rate;
  }
}

TEST(BoundaryGrid, KnownOnceTheRateIsUnlessEveryCountIsInSamples) {
  const jf::FitterParams d;  // durations: the grid waits for the measured rate
  EXPECT_FALSE(jf::BoundaryGrid::once_known(d, std::nullopt).has_value());
  const auto at40 = jf::BoundaryGrid::once_known(d, 40.0);
  ASSERT_TRUE(at40.has_value());
  EXPECT_EQ(at40->check_every(), 10u);
  EXPECT_EQ(at40->window(), 200u);

  jf::FitterParams fixed;  // every count in samples: known at once, whatever the rate
  fixed.window = 500;
  fixed.check_every = 20;
  const auto now = jf::BoundaryGrid::once_known(fixed, std::nullopt);
  ASSERT_TRUE(now.has_value());
  EXPECT_EQ(now->rate_hz(), jf::kFallbackRateHz);
  EXPECT_EQ(now->check_every(), 20u);
  const auto measured = jf::BoundaryGrid::once_known(fixed, 1000.0);
  ASSERT_TRUE(measured.has_value());
  EXPECT_EQ(measured->rate_hz(), jf::kFallbackRateHz);  // the measured rate changes nothing
  EXPECT_EQ(measured->check_every(), 20u);
}

// The fusion service has no fitter: it takes the grid from its own fusion's measured rate. At
// a rate other than the fallback, its grid must be the fitter's, and every update the fitter
// sends must end on it, one per boundary.
TEST(BoundaryGrid, FitterAndFusionDeriveTheSameGridFromTheirOwnRate) {
  jf::sim::SimParams sp;
  sp.rate_hz = 200.0;
  sp.duration_s = 12.0;
  auto sim = jf::sim::simulate(sp);
  ASSERT_TRUE(sim.is_ok()) << sim.status().message();
  const auto& samples = sim.value().samples;
  const jf::FitterParams given;
  jf::ParameterFitter fitter(given, {});
  jf::AngleFusion fusion{jf::FusionParams{}, {}};
  EXPECT_FALSE(fitter.grid().has_value());  // durations: not before the rate is measured
  std::optional<jf::BoundaryGrid> fusion_grid;
  std::vector<jf::ParamsUpdate> updates;
  for (const auto& s : samples) {
    if (auto u = fitter.push(s)) updates.push_back(*u);
    if (auto out = fusion.push(s)) {
      if (!fusion_grid)
        fusion_grid = jf::BoundaryGrid::once_known(
            given, fusion.rate_known() ? std::optional<double>(fusion.rate_hz()) : std::nullopt);
      // No output is a boundary before the fusion knows the grid.
      if (!fusion_grid) EXPECT_LT(out->index + 1, static_cast<std::uint64_t>(jf::kRateProbeSamples));
    }
  }
  for (const auto& u : fitter.finish()) updates.push_back(u);
  ASSERT_TRUE(fitter.grid().has_value());
  ASSERT_TRUE(fusion_grid.has_value());
  EXPECT_EQ(fitter.grid()->rate_hz(), fusion_grid->rate_hz());
  EXPECT_EQ(fitter.grid()->check_every(), 50u);
  EXPECT_EQ(fusion_grid->check_every(), fitter.grid()->check_every());
  EXPECT_EQ(fusion_grid->hop(), fitter.grid()->hop());
  EXPECT_EQ(fusion_grid->window(), fitter.grid()->window());
  ASSERT_EQ(updates.size(), samples.size() / 50u);
  for (std::size_t i = 0; i < updates.size(); ++i) {
    EXPECT_TRUE(fusion_grid->is_boundary(updates[i].boundary_sample)) << i;
    EXPECT_EQ(fusion_grid->boundary_index(updates[i].boundary_sample), i);
    EXPECT_EQ(updates[i].boundary_index, i);
    EXPECT_EQ(updates[i].kind == jf::BoundaryKind::Window, fusion_grid->is_window(updates[i].boundary_sample)) << i;
  }
}
