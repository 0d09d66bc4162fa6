// The embedded schema is a FileDescriptorSet from which a generic decoder (no generated code)
// decodes our messages exactly; proto2 presence keeps -0.0 and NaN payloads bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include <google/protobuf/descriptor.pb.h>
#include <google/protobuf/dynamic_message.h>

#include "jointflow/recording/conventions.hpp"
#include "jointflow/recording/descriptor_set.hpp"
#include "recording.pb.h"

namespace {

using namespace jointflow;

std::uint64_t bits(double d) {
  std::uint64_t u;
  std::memcpy(&u, &d, 8);
  return u;
}

TEST(RecordingSchema, DescriptorSetDecodesMessagesWithoutGeneratedCode) {
  const auto schema = recording::protobuf_schema(1, recording::ImuSample::descriptor());
  EXPECT_EQ(schema.name, "jointflow.recording.ImuSample");
  EXPECT_EQ(schema.encoding, "protobuf");
  google::protobuf::FileDescriptorSet set;
  ASSERT_TRUE(set.ParseFromArray(schema.data.data(), int(schema.data.size())));
  ASSERT_EQ(set.file_size(), 1);  // recording.proto has no imports
  EXPECT_EQ(set.file(0).name(), "recording.proto");

  google::protobuf::DescriptorPool pool;
  for (const auto& f : set.file()) ASSERT_NE(pool.BuildFile(f), nullptr);
  const auto* d = pool.FindMessageTypeByName(schema.name);
  ASSERT_NE(d, nullptr);

  recording::ImuSample s;
  s.set_sensor_id("thigh");
  s.set_seq(41);
  s.set_timestamp_ns(-5);
  s.set_time_s(-0.0);
  for (double g : {0.1, -0.0, std::numeric_limits<double>::quiet_NaN()}) s.add_gyro(g);
  for (double a : {9.81, 0.0, -1e-300}) s.add_accel(a);
  s.set_flags(3);
  const std::string wire = s.SerializeAsString();

  google::protobuf::DynamicMessageFactory factory(&pool);
  std::unique_ptr<google::protobuf::Message> m(factory.GetPrototype(d)->New());
  ASSERT_TRUE(m->ParseFromString(wire));
  const auto* refl = m->GetReflection();
  EXPECT_EQ(refl->GetString(*m, d->FindFieldByName("sensor_id")), "thigh");
  EXPECT_EQ(refl->GetUInt64(*m, d->FindFieldByName("seq")), 41u);
  EXPECT_TRUE(refl->HasField(*m, d->FindFieldByName("time_s")));  // -0.0 was encoded
  EXPECT_EQ(bits(refl->GetDouble(*m, d->FindFieldByName("time_s"))), bits(-0.0));
  EXPECT_EQ(refl->FieldSize(*m, d->FindFieldByName("gyro")), 3);

  recording::ImuSample back;
  ASSERT_TRUE(back.ParseFromString(wire));
  EXPECT_EQ(bits(back.time_s()), bits(-0.0));
  EXPECT_EQ(bits(back.gyro(2)), bits(s.gyro(2)));
  EXPECT_EQ(back.SerializeAsString(), wire);
}

TEST(RecordingSchema, EveryKnownTopicHasASchemaAndUnits) {
  for (const auto& t : recording::known_topics()) {
    ASSERT_NE(t.descriptor, nullptr) << t.topic;
    EXPECT_FALSE(t.units.empty()) << t.topic;
    EXPECT_EQ(recording::find_topic(t.topic), &t);
  }
  EXPECT_EQ(recording::find_topic("nope"), nullptr);
}

}  // namespace
