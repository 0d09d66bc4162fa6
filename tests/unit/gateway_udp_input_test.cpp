// The gateway's UDP decoder (services/gateway/udp_input.cpp) on unknown and hostile sensor ids,
// and the readiness gate (readiness_gate.hpp): issue 9, section 2.
#include <gtest/gtest.h>
#include <google/protobuf/stubs/logging.h>

#include <string>
#include <vector>

#include "imu_packet.pb.h"
#include "jointflow/svc/config.hpp"
#include "readiness_gate.hpp"
#include "udp_input.hpp"

namespace gw = jointflow::gateway;

namespace {

const jointflow::svc::LoadedConfig& config() {
  static const auto cfg = [] {
    auto r = jointflow::svc::parse_config(
        "sensor { id: \"thigh\" }\nsensor { id: \"shank\" }\n"
        "joint { id: \"knee\" proximal: \"thigh\" distal: \"shank\" }\n",
        "udp_input_test.pbtxt", "");
    EXPECT_TRUE(r) << r.status().message();
    return *r;
  }();
  return cfg;
}

std::string packet(const std::string& sensor_id, std::uint64_t seq = 0) {
  jointflow::wire::ImuPacket p;
  p.set_protocol_version(1);
  p.set_sensor_id(sensor_id);
  auto* r = p.add_reading();
  r->set_seq(seq);
  r->set_timestamp_ns(1'000'000'000 + static_cast<std::int64_t>(seq) * 10'000'000);
  r->set_az(9.81);
  return p.SerializeAsString();
}

bool decode(gw::UdpInput& in, const std::string& d) {
  std::vector<gw::Reading> out;
  std::vector<std::string> eos;
  return in.decode(d.data(), d.size(), out, eos);
}

int g_protobuf_errors = 0;
void count_protobuf_log(google::protobuf::LogLevel level, const char*, int, const std::string&) {
  if (level >= google::protobuf::LOGLEVEL_ERROR) ++g_protobuf_errors;
}

}  // namespace

TEST(UdpInput, UnknownSensorIdsAreNamedOnceEachAndCounted) {
  gw::UdpInput in(config(), false);
  EXPECT_TRUE(decode(in, packet("thigh")));
  for (int i = 0; i < 5; ++i) EXPECT_FALSE(decode(in, packet("hip")));
  EXPECT_FALSE(decode(in, packet("ankle")));
  EXPECT_EQ(in.take_new_unknown_ids(), (std::vector<std::string>{"hip", "ankle"}));
  EXPECT_FALSE(decode(in, packet("hip")));
  EXPECT_TRUE(in.take_new_unknown_ids().empty()) << "a name already reported is not reported again";
  EXPECT_EQ(in.unknown_ids().at("hip"), 6u);
  EXPECT_EQ(in.unknown_ids().at("ankle"), 1u);
  EXPECT_EQ(in.stats().unknown_sensor, 7u);
  EXPECT_EQ(in.stats().malformed, 7u) << "unknown ids stay counted as malformed datagrams too";
}

TEST(UdpInput, UnknownIdsAreBoundedInNumber) {
  gw::UdpInput in(config(), false);
  for (int i = 0; i < 100; ++i) decode(in, packet("s" + std::to_string(i)));
  EXPECT_EQ(in.take_new_unknown_ids().size(), gw::UdpInput::kMaxUnknownIds);
  EXPECT_EQ(in.unknown_ids().size(), gw::UdpInput::kMaxUnknownIds);
  EXPECT_EQ(in.unknown_others(), 100u - gw::UdpInput::kMaxUnknownIds);
  EXPECT_EQ(in.stats().unknown_sensor, 100u);
}

TEST(UdpInput, InvalidUtf8IdIsEscapedAndProtobufStaysQuiet) {
  g_protobuf_errors = 0;
  auto* previous = google::protobuf::SetLogHandler(&count_protobuf_log);
  gw::UdpInput in(config(), false);
  const std::string bad = std::string("th\xff\xfe", 4) + "gh\\";
  for (int i = 0; i < 50; ++i) EXPECT_FALSE(decode(in, packet(bad)));
  google::protobuf::SetLogHandler(previous);
  EXPECT_EQ(g_protobuf_errors, 0) << "protobuf logged an error per datagram (sensor_id must be bytes)";
  EXPECT_EQ(in.take_new_unknown_ids(), (std::vector<std::string>{"th\\xff\\xfegh\\x5c"}));
  EXPECT_EQ(in.stats().unknown_sensor, 50u) << "the datagrams parse; the id is unknown";
}

TEST(UdpInput, EscapedIdIsShortAndPrintable) {
  const std::string id = gw::escape_sensor_id(std::string(1000, '\n'));
  EXPECT_EQ(id.substr(0, 8), "\\x0a\\x0a");
  EXPECT_NE(id.find("...(1000 bytes)"), std::string::npos);
  EXPECT_LE(id.size(), 64u * 4 + 20);
  EXPECT_EQ(gw::escape_sensor_id("thigh"), "thigh");
}

TEST(ReadinessGate, CountsReadingsBeforeReadyPerSensor) {
  gw::ReadinessGate g(2);
  EXPECT_FALSE(g.ready());
  EXPECT_EQ(g.update(1), gw::ReadinessGate::Change::None);
  g.lose("thigh");
  g.lose("thigh");
  g.lose("shank");
  EXPECT_EQ(g.update(2), gw::ReadinessGate::Change::BecameReady);
  EXPECT_TRUE(g.ready());
  EXPECT_EQ(g.describe_lost(), " shank=1 thigh=2");
  EXPECT_EQ(g.update(0), gw::ReadinessGate::Change::BecameUnready);
  g.lose("shank");
  EXPECT_EQ(g.lost_total(), 4u);
  EXPECT_EQ(g.lost().at("shank"), 2u);
}

TEST(ReadinessGate, AtLeastOneReader) {
  gw::ReadinessGate g(0);
  EXPECT_EQ(g.required(), 1);
  EXPECT_EQ(g.update(0), gw::ReadinessGate::Change::None);
  EXPECT_FALSE(g.ready());
  EXPECT_EQ(gw::ReadinessGate(1).describe_lost(), " none");
}
