// The angle status model (core/include/jointflow/angle_status.hpp): the precedence of its inputs
// over every combination, the wire codes and CSV labels every output depends on, and AngleFusion
// taking its outputs' status from it (issue 10 §1).
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <tuple>

#include "jointflow/angle_status.hpp"
#include "jointflow/fusion.hpp"
#include "jointflow/sim/simulate.hpp"

namespace jf = jointflow;
using jf::AngleStatus;
using jf::FitStatus;
using jf::ParamsFreshness;

namespace {
constexpr ParamsFreshness kCur = ParamsFreshness::Current;
constexpr ParamsFreshness kOld = ParamsFreshness::Stale;

struct Row {
  bool sensor_lost;
  bool has_params;
  ParamsFreshness freshness;
  FitStatus fit;
  AngleStatus expected;
};

// Every combination of the inputs (2 x 2 x 2 x 4 = 32), written out by hand from the precedence
// documented in angle_status.hpp: lost > no parameters > stale > slip refit > held > tracking.
const Row kTable[] = {
    // a lost sensor outranks everything
    {true, false, kCur, FitStatus::Initialising, AngleStatus::SensorLost},
    {true, false, kCur, FitStatus::Fitted, AngleStatus::SensorLost},
    {true, false, kCur, FitStatus::Held, AngleStatus::SensorLost},
    {true, false, kCur, FitStatus::SlipRefit, AngleStatus::SensorLost},
    {true, false, kOld, FitStatus::Initialising, AngleStatus::SensorLost},
    {true, false, kOld, FitStatus::Fitted, AngleStatus::SensorLost},
    {true, false, kOld, FitStatus::Held, AngleStatus::SensorLost},
    {true, false, kOld, FitStatus::SlipRefit, AngleStatus::SensorLost},
    {true, true, kCur, FitStatus::Initialising, AngleStatus::SensorLost},
    {true, true, kCur, FitStatus::Fitted, AngleStatus::SensorLost},
    {true, true, kCur, FitStatus::Held, AngleStatus::SensorLost},
    {true, true, kCur, FitStatus::SlipRefit, AngleStatus::SensorLost},
    {true, true, kOld, FitStatus::Initialising, AngleStatus::SensorLost},
    {true, true, kOld, FitStatus::Fitted, AngleStatus::SensorLost},
    {true, true, kOld, FitStatus::Held, AngleStatus::SensorLost},
    {true, true, kOld, FitStatus::SlipRefit, AngleStatus::SensorLost},
    // no parameters: initialising, whether the fitter is quiet or not
    {false, false, kCur, FitStatus::Initialising, AngleStatus::Initialising},
    {false, false, kCur, FitStatus::Fitted, AngleStatus::Initialising},
    {false, false, kCur, FitStatus::Held, AngleStatus::Initialising},
    {false, false, kCur, FitStatus::SlipRefit, AngleStatus::Initialising},
    {false, false, kOld, FitStatus::Initialising, AngleStatus::Initialising},
    {false, false, kOld, FitStatus::Fitted, AngleStatus::Initialising},
    {false, false, kOld, FitStatus::Held, AngleStatus::Initialising},
    {false, false, kOld, FitStatus::SlipRefit, AngleStatus::Initialising},
    // parameters, not current: stale, whatever their fit status
    {false, true, kOld, FitStatus::Initialising, AngleStatus::Stale},
    {false, true, kOld, FitStatus::Fitted, AngleStatus::Stale},
    {false, true, kOld, FitStatus::Held, AngleStatus::Stale},
    {false, true, kOld, FitStatus::SlipRefit, AngleStatus::Stale},
    // parameters, current: the fit status of the update in use
    {false, true, kCur, FitStatus::Initialising, AngleStatus::Tracking},
    {false, true, kCur, FitStatus::Fitted, AngleStatus::Tracking},
    {false, true, kCur, FitStatus::Held, AngleStatus::Held},
    {false, true, kCur, FitStatus::SlipRefit, AngleStatus::SlipRecovery},
};

jf::AngleStatusInputs inputs_of(const Row& r) {
  jf::AngleStatusInputs in;
  in.sensor_lost = r.sensor_lost;
  in.has_params = r.has_params;
  in.freshness = r.freshness;
  in.fit_status = r.fit;
  return in;
}
}  // namespace

TEST(AngleStatus, TableCoversEveryCombinationOnce) {
  std::set<std::tuple<bool, bool, int, int>> seen;
  for (const Row& r : kTable)
    seen.insert({r.sensor_lost, r.has_params, static_cast<int>(r.freshness), static_cast<int>(r.fit)});
  EXPECT_EQ(seen.size(), 2u * 2u * 2u * 4u);
  EXPECT_EQ(std::size(kTable), seen.size()) << "a combination is listed twice";
}

TEST(AngleStatus, PrecedenceOverEveryCombination) {
  for (const Row& r : kTable)
    EXPECT_EQ(jf::decide_angle_status(inputs_of(r)), r.expected)
        << "sensor_lost " << r.sensor_lost << " has_params " << r.has_params << " freshness "
        << jf::to_string(r.freshness) << " fit " << jf::to_string(r.fit) << ": expected "
        << jf::to_string(r.expected);
}

// The codes travel in JointAngle.status and the labels are the angle CSV's status column: a change
// here changes recordings and every output compared byte for byte.
TEST(AngleStatus, WireCodesAndLabelsAreFixed) {
  const std::pair<int, const char*> codes[] = {{0, "initialising"}, {1, "tracking"},      {2, "held"},
                                               {3, "slip_recovery"}, {4, "stale"}, {5, "sensor_lost"}};
  for (const auto& [code, name] : codes) {
    EXPECT_STREQ(jf::to_string(static_cast<AngleStatus>(code)), name);
    EXPECT_STREQ(jf::angle_status_name(code), name);
    if (code != 5) EXPECT_EQ(jf::angle_status_label(static_cast<AngleStatus>(code), "ignored"), name);
  }
  EXPECT_EQ(static_cast<int>(AngleStatus::Stale), 4);
  EXPECT_EQ(static_cast<int>(AngleStatus::SensorLost), 5);
  EXPECT_STREQ(jf::angle_status_name(-1), "unknown");
  EXPECT_STREQ(jf::angle_status_name(6, "none"), "none");
  EXPECT_EQ(jf::angle_status_label(AngleStatus::SensorLost, "thigh+shank"), "sensor_lost:thigh+shank");
  EXPECT_EQ(jf::angle_status_label(AngleStatus::SensorLost, "a,b\"c\n\r"), "sensor_lost:a_b_c__");
}

// AngleFusion's outputs take their status from the model: initialising before parameters (even
// when told they are stale), then the fit status of the update in use, stale while the caller
// says the parameters are not current, and back.
TEST(AngleStatus, FusionOutputsFollowTheModel) {
  jf::sim::SimParams sp;
  sp.duration_s = 12.0;
  sp.seed = 3;
  auto sim = jf::sim::simulate(sp);
  ASSERT_TRUE(sim.is_ok()) << sim.status().message();
  const auto& s = sim.value();
  ASSERT_GT(s.samples.size(), 1000u);

  jf::AngleFusion f(jf::FusionParams{}, {});
  f.set_params_freshness(ParamsFreshness::Stale);  // the fitter is quiet from the start
  std::vector<jf::AngleOutput> out;
  auto update = [&](std::uint64_t version, FitStatus st, std::uint64_t at) {
    jf::ParamsUpdate u;
    u.version = version;
    u.has_params = true;
    u.status = st;
    u.params = s.truth[at];
    u.boundary_sample = at;
    return u;
  };
  for (const auto& x : s.samples) {
    const auto o = f.push(x);
    if (!o) continue;
    out.push_back(*o);
    EXPECT_EQ(f.status_inputs().has_params, o->index >= 200) << o->index;
    if (o->index == 199) {
      f.adopt(update(1, FitStatus::Fitted, 199));
    } else if (o->index == 299) {
      f.set_params_freshness(ParamsFreshness::Current);
    } else if (o->index == 399) {
      f.adopt(update(1, FitStatus::Held, 399));  // a held window confirms version 1
    } else if (o->index == 499) {
      f.adopt(update(2, FitStatus::SlipRefit, 499));
    } else if (o->index == 599) {
      f.set_params_freshness(ParamsFreshness::Stale);
    } else if (o->index == 699) {
      f.set_params_freshness(ParamsFreshness::Current);
      f.adopt(update(3, FitStatus::Fitted, 699));
    }
  }
  ASSERT_GT(out.size(), 800u);
  auto expected = [](std::uint64_t i) {
    if (i < 200) return AngleStatus::Initialising;
    if (i < 300) return AngleStatus::Stale;
    if (i < 400) return AngleStatus::Tracking;
    if (i < 500) return AngleStatus::Held;
    if (i < 600) return AngleStatus::SlipRecovery;
    if (i < 700) return AngleStatus::Stale;
    return AngleStatus::Tracking;
  };
  for (const auto& o : out) {
    ASSERT_EQ(o.status, expected(o.index)) << "output " << o.index;
    ASSERT_EQ(std::isnan(o.angle), o.index < 200) << "output " << o.index;
  }
}
