// The config loader's structural rules (services/common/src/config.cpp, load_config): sensors and
// joints present, ids non-empty and unique, a joint's sensors known and distinct. Each bad config
// is refused with the file, line and column of the field at fault and the rule's message; the
// ranges of the numeric fields are config_ranges_test's.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "jointflow/svc/config.hpp"

namespace {

struct Case {
  std::string text;
  std::string expected;  // a substring of the refusal: "cfg.pbtxt:LINE:COL: path: rule"
};

const std::vector<Case>& cases() {
  static const std::vector<Case> c = {
      {"joint { id: \"k\" proximal: \"a\" distal: \"b\" }\n", "cfg.pbtxt: sensor: at least one sensor is needed"},
      {"sensor { id: \"a\" }\nsensor { id: \"b\" }\n", "cfg.pbtxt: joint: at least one joint is needed"},
      {"sensor { id: \"a\" }\nsensor { id: \"\" }\njoint { id: \"k\" proximal: \"a\" distal: \"b\" }\n",
       "cfg.pbtxt:2:10: sensor[1].id: must not be empty"},
      {"sensor { id: \"a\" }\nsensor { id: \"a\" }\njoint { id: \"k\" proximal: \"a\" distal: \"b\" }\n",
       "cfg.pbtxt:2:10: sensor[1].id: duplicate sensor id 'a'"},
      {"sensor { id: \"a\" }\nsensor { id: \"b\" }\njoint { id: \"\" proximal: \"a\" distal: \"b\" }\n",
       "cfg.pbtxt:3:9: joint[0].id: must not be empty"},
      {"sensor { id: \"a\" }\nsensor { id: \"b\" }\njoint { id: \"k\" proximal: \"a\" distal: \"b\" }\n"
       "joint { id: \"k\" proximal: \"b\" distal: \"a\" }\n",
       "cfg.pbtxt:4:9: joint[1].id: duplicate joint id 'k'"},
      {"sensor { id: \"a\" }\nsensor { id: \"b\" }\njoint { id: \"k\" proximal: \"x\" distal: \"b\" }\n",
       "cfg.pbtxt:3:17: joint[0].proximal: unknown sensor 'x'"},
      {"sensor { id: \"a\" }\nsensor { id: \"b\" }\njoint { id: \"k\" proximal: \"a\" distal: \"y\" }\n",
       "cfg.pbtxt:3:31: joint[0].distal: unknown sensor 'y'"},
      {"sensor { id: \"a\" }\nsensor { id: \"b\" }\njoint { id: \"k\" proximal: \"a\" distal: \"a\" }\n",
       "cfg.pbtxt:3:31: joint[0].distal: same sensor as proximal"},
  };
  return c;
}

}  // namespace

TEST(ConfigStructure, EachRuleIsRefusedWithFileLineColumnAndField) {
  for (const Case& c : cases()) {
    auto r = jointflow::svc::parse_config(c.text, "cfg.pbtxt", "");
    if (r.is_ok()) {
      ADD_FAILURE() << "accepted:\n" << c.text;
      continue;
    }
    EXPECT_EQ(r.status().code(), jointflow::StatusCode::InvalidArgument) << c.text;
    EXPECT_NE(r.status().message().find(c.expected), std::string::npos)
        << "config:\n" << c.text << "expected: " << c.expected << "\nmessage:  " << r.status().message();
  }
}

TEST(ConfigStructure, TheSmallestValidConfigIsAccepted) {
  auto r = jointflow::svc::parse_config(
      "sensor { id: \"a\" }\nsensor { id: \"b\" }\njoint { id: \"k\" proximal: \"a\" distal: \"b\" }\n", "cfg.pbtxt", "");
  ASSERT_TRUE(r.is_ok()) << r.status().message();
  ASSERT_EQ(r.value().joints.size(), 1u);
  EXPECT_EQ(r.value().joints[0].proximal, "a");
  EXPECT_EQ(r.value().joints[0].distal, "b");
}
