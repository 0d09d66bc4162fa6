// dds.live_heartbeat_ms (services/common dds.cpp): in live mode the stream writers (IMU and angles,
// both layouts) heartbeat at the configured period (default 100 ms), every other writer and every
// lockstep writer keeps the profile's 20 ms, and the config refuses periods outside [5, 1000] ms.
// A real participant on the loopback-only profile (deploy/jointflow-qos.xml, jointflow_localhost),
// DDS domain 224; no sample is exchanged, only the writers' QoS is read back.
#include <gtest/gtest.h>

#include <string>

#include "jointflow/svc/config.hpp"
#include "jointflow/svc/dds.hpp"


using jointflow::Result;
using namespace jointflow::svc;

namespace {

const std::string kQos = std::string(JOINTFLOW_DATA_DIR) + "/../deploy/jointflow-qos.xml";

Result<LoadedConfig> make_config(const std::string& mode, const std::string& dds_extra) {
  return parse_config("sensor { id: \"t\" } sensor { id: \"s\" }\njoint { id: \"knee\" proximal: \"t\" distal: \"s\" }\n"
                      "mode: " + mode + "\ndds { domain_id: 224 profiles_file: \"" + kQos +
                          "\" participant_profile: \"jointflow_localhost\" " + dds_extra + " }\n",
                      "hb.pbtxt", ".");
}

// The heartbeat period of a new writer on `t`, ms.
long heartbeat_ms(DdsNode& node, TopicId t) {
  jointflow::svc::dds::DataWriter* w = node.writer(t);
  if (!w) return -1;
  const auto& p = w->get_qos().reliable_writer_qos().times.heartbeatPeriod;
  return static_cast<long>(p.seconds) * 1000 + static_cast<long>(p.nanosec / 1'000'000);
}

}  // namespace

TEST(LiveHeartbeat, StreamWritersUseItAndNothingElseDoes) {
  auto cfg = make_config("LIVE", "");
  ASSERT_TRUE(static_cast<bool>(cfg)) << cfg.status().message();
  auto node = DdsNode::create(*cfg, -1, "live_heartbeat_test");
  ASSERT_TRUE(static_cast<bool>(node)) << node.status().message();
  for (TopicId t : {TopicId::ImuFrame, TopicId::Imu, TopicId::AngleFrame, TopicId::Angle})
    EXPECT_EQ(heartbeat_ms(**node, t), kLiveHeartbeatMs) << topic_name(t);
  EXPECT_EQ(heartbeat_ms(**node, TopicId::Params), 50);  // the profile's 50 ms: not a stream
}

TEST(LiveHeartbeat, TheConfiguredPeriodIsUsed) {
  auto cfg = make_config("LIVE", "live_heartbeat_ms: 35");
  ASSERT_TRUE(static_cast<bool>(cfg)) << cfg.status().message();
  auto node = DdsNode::create(*cfg, -1, "live_heartbeat_test");
  ASSERT_TRUE(static_cast<bool>(node)) << node.status().message();
  EXPECT_EQ(heartbeat_ms(**node, TopicId::ImuFrame), 35);
  EXPECT_EQ(heartbeat_ms(**node, TopicId::AngleFrame), 35);
}

TEST(LiveHeartbeat, LockstepKeepsTheProfilesPeriod) {
  auto cfg = make_config("LOCKSTEP", "live_heartbeat_ms: 300");
  ASSERT_TRUE(static_cast<bool>(cfg)) << cfg.status().message();
  auto node = DdsNode::create(*cfg, -1, "live_heartbeat_test");
  ASSERT_TRUE(static_cast<bool>(node)) << node.status().message();
  EXPECT_EQ(heartbeat_ms(**node, TopicId::ImuFrame), 20);
  EXPECT_EQ(heartbeat_ms(**node, TopicId::AngleFrame), 20);
}

TEST(LiveHeartbeat, ConfigRefusesPeriodsOutsideTheRange) {
  for (const char* v : {"4", "1001"}) {
    const auto cfg = make_config("LIVE", std::string("live_heartbeat_ms: ") + v);
    ASSERT_FALSE(static_cast<bool>(cfg)) << v;
    EXPECT_NE(cfg.status().message().find("live_heartbeat_ms"), std::string::npos) << cfg.status().message();
  }
  EXPECT_TRUE(static_cast<bool>(make_config("LIVE", "live_heartbeat_ms: 5")));
  EXPECT_TRUE(static_cast<bool>(make_config("LIVE", "live_heartbeat_ms: 1000")));
}
