// The fusion's history holds a whole fitting window (core fit_history_to_window, pipeline.hpp):
// derived when not given, refused when given shorter than the window; the same rule in the core
// and in the services' config loader (the offline CLI's side: offline_cli_test.cpp,
// "HistoryShorterThanTheWindowIsRefused").
#include <gtest/gtest.h>

#include <string>

#include "jointflow/pipeline.hpp"
#include "jointflow/svc/config.hpp"

namespace {

using jointflow::PipelineParams;
using jointflow::fit_history_to_window;

bool has(const std::string& hay, const std::string& needle) { return hay.find(needle) != std::string::npos; }

TEST(HistoryRule, NotGivenIsDerivedFromTheWindow) {
  PipelineParams p;  // window_s 5, history_s 20
  ASSERT_TRUE(fit_history_to_window(p, false).is_ok());
  EXPECT_EQ(p.fusion.history, 0);
  EXPECT_EQ(p.fusion.history_s, 20.0);
  p.fitter.window_s = 45.0;  // longer than the default history: raised
  ASSERT_TRUE(fit_history_to_window(p, false).is_ok());
  EXPECT_EQ(p.fusion.history_s, 45.0);
  PipelineParams w;
  w.fitter.window = 500;  // in samples: the former fixed 2048 ...
  ASSERT_TRUE(fit_history_to_window(w, false).is_ok());
  EXPECT_EQ(w.fusion.history, 2048);
  PipelineParams big;
  big.fitter.window = 5000;  // ... or the window when longer
  ASSERT_TRUE(fit_history_to_window(big, false).is_ok());
  EXPECT_EQ(big.fusion.history, 5000);
}

TEST(HistoryRule, GivenShorterThanTheWindowIsRefusedNotRaised) {
  PipelineParams p;
  p.fitter.window = 3000;
  p.fusion.history = 1000;
  const auto s = fit_history_to_window(p, false);
  ASSERT_FALSE(s.is_ok());
  EXPECT_TRUE(has(s.message(), "history must be >= fitter.window: 1000 < 3000 samples")) << s.message();
  EXPECT_EQ(p.fusion.history, 1000);  // left as given
  p.fusion.history = 3000;            // equal is enough
  EXPECT_TRUE(fit_history_to_window(p, false).is_ok());
  EXPECT_EQ(p.fusion.history, 3000);

  PipelineParams q;
  q.fitter.window_s = 30.0;
  q.fusion.history_s = 10.0;
  const auto t = fit_history_to_window(q, true);
  ASSERT_FALSE(t.is_ok());
  EXPECT_TRUE(has(t.message(), "history_s must be >= fitter.window_s: 10 < 30 s")) << t.message();
  EXPECT_EQ(q.fusion.history_s, 10.0);
  q.fusion.history_s = 30.0;
  EXPECT_TRUE(fit_history_to_window(q, true).is_ok());
  EXPECT_EQ(q.fusion.history_s, 30.0);
}

// A history in the other unit than the window cannot be compared before the data's rate is known:
// kept as given (never replaced by the derived one).
TEST(HistoryRule, GivenInTheOtherUnitIsKept) {
  PipelineParams p;
  p.fitter.window = 500;
  p.fusion.history_s = 60.0;
  ASSERT_TRUE(fit_history_to_window(p, true).is_ok());
  EXPECT_EQ(p.fusion.history, 0);  // the history_s given is used, not max(2048, window)
  EXPECT_EQ(p.fusion.history_s, 60.0);
  PipelineParams q;  // window_s 5
  q.fusion.history = 64;
  ASSERT_TRUE(fit_history_to_window(q, false).is_ok());
  EXPECT_EQ(q.fusion.history, 64);
}

// The config loader: the same rule, with the file, line, column and field path of the history
// that is too short (a joint's own fusion, or the top level's).
TEST(HistoryRule, TheConfigLoaderAppliesTheSameRule) {
  const std::string base = "sensor { id: \"a\" }\nsensor { id: \"b\" }\n";
  const std::string joint = "joint { id: \"k\" proximal: \"a\" distal: \"b\" }\n";
  {
    auto r = jointflow::svc::parse_config(base + joint + "fitter { window: 3000 }\nfusion { history: 1000 }\n",
                                          "cfg.pbtxt", "");
    ASSERT_FALSE(r.is_ok());
    EXPECT_TRUE(has(r.status().message(), "cfg.pbtxt:5:10: fusion.history must be >= fitter.window: 1000 < 3000 samples"))
        << r.status().message();
  }
  {
    auto r = jointflow::svc::parse_config(
        base + "joint { id: \"k\" proximal: \"a\" distal: \"b\" fusion { history_s: 10 } }\nfitter { window_s: 30 }\n",
        "cfg.pbtxt", "");
    ASSERT_FALSE(r.is_ok());
    EXPECT_TRUE(has(r.status().message(),
                    "cfg.pbtxt:3:52: joint[0].fusion.history_s must be >= fitter.window_s: 10 < 30 s"))
        << r.status().message();
  }
  {  // not given: derived, as jointflow-offline derives it
    auto r = jointflow::svc::parse_config(base + joint + "fitter { window_s: 45 }\n", "cfg.pbtxt", "");
    ASSERT_TRUE(r.is_ok()) << r.status().message();
    EXPECT_EQ(r->joints[0].params.fusion.history_s, 45.0);
    auto w = jointflow::svc::parse_config(base + joint + "fitter { window: 5000 }\n", "cfg.pbtxt", "");
    ASSERT_TRUE(w.is_ok()) << w.status().message();
    EXPECT_EQ(w->joints[0].params.fusion.history, 5000);
  }
  {  // given long enough, or in the other unit: kept as given
    auto r = jointflow::svc::parse_config(base + joint + "fitter { window: 500 }\nfusion { history_s: 60 }\n",
                                          "cfg.pbtxt", "");
    ASSERT_TRUE(r.is_ok()) << r.status().message();
    EXPECT_EQ(r->joints[0].params.fusion.history, 0);
    EXPECT_EQ(r->joints[0].params.fusion.history_s, 60.0);
  }
}

}  // namespace
