// The protocol pieces of jointflow-foxglove without sockets: frame layout, base64, JSON requests
// (hostile ones included), and the per-client queue's drop-oldest bound.
#include <gtest/gtest.h>

#include "client_queue.hpp"
#include "ws_messages.hpp"

using namespace jointflow::foxglove;

TEST(FoxgloveWs, MessageDataFrameLayout) {
  const std::string f = message_data_frame(0x04030201u, 0x0807060504030201ull, "xyz");
  ASSERT_EQ(f.size(), 1u + 4u + 8u + 3u);
  EXPECT_EQ(std::uint8_t(f[0]), 0x01);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(std::uint8_t(f[1 + i]), i + 1) << "subscription id byte " << i;
  for (int i = 0; i < 8; ++i) EXPECT_EQ(std::uint8_t(f[5 + i]), i + 1) << "timestamp byte " << i;
  EXPECT_EQ(f.substr(13), "xyz");
}

TEST(FoxgloveWs, Base64Rfc4648Vectors) {
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64("foob"), "Zm9vYg==");
  EXPECT_EQ(base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64(std::string("\xff\x00\x80", 3)), "/wCA");
}

TEST(FoxgloveWs, JsonStringEscapes) {
  EXPECT_EQ(json_string("a\"b\\c\n\x01"), "\"a\\\"b\\\\c\\n\\u0001\"");
}

TEST(FoxgloveWs, ParsesSubscribeAndUnsubscribe) {
  ClientRequest r = parse_client_request(
      R"({"op":"subscribe","subscriptions":[{"id":7,"channelId":2},{"id":8,"channelId":4}]})");
  ASSERT_EQ(r.op, ClientRequest::Op::Subscribe) << r.error;
  ASSERT_EQ(r.subscriptions.size(), 2u);
  EXPECT_EQ(r.subscriptions[1], std::make_pair(8u, 4u));
  r = parse_client_request(R"({"op":"unsubscribe","subscriptionIds":[7]})");
  ASSERT_EQ(r.op, ClientRequest::Op::Unsubscribe);
  EXPECT_EQ(r.unsubscribe_ids, std::vector<std::uint32_t>{7});
  r = parse_client_request(R"({"op":"subscribeParameterUpdates","parameterNames":[]})");
  EXPECT_EQ(r.op, ClientRequest::Op::Unsupported);
  EXPECT_EQ(r.error, "subscribeParameterUpdates");
}

TEST(FoxgloveWs, RejectsHostileRequests) {
  for (const char* bad : {"", "{not json", "[]", "42", R"({"op":1})", R"({"subscriptions":[]})",
                          R"({"op":"subscribe"})", R"({"op":"subscribe","subscriptions":[1]})",
                          R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})",
                          R"({"op":"subscribe","subscriptions":[{"id":1.5,"channelId":1}]})",
                          R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":1}]})",
                          R"({"op":"subscribe","subscriptions":[{"id":"1","channelId":1}]})",
                          R"({"op":"unsubscribe","subscriptionIds":[null]})"}) {
    const ClientRequest r = parse_client_request(bad);
    EXPECT_EQ(r.op, ClientRequest::Op::Invalid) << bad;
    EXPECT_FALSE(r.error.empty()) << bad;
  }
  EXPECT_EQ(parse_client_request(std::string(2u << 20, ' ')).op, ClientRequest::Op::Invalid);
}

TEST(FoxgloveWs, QueueDropsOldestAndCounts) {
  ClientQueue q(3);
  for (int i = 0; i < 5; ++i) q.push(std::to_string(i));
  EXPECT_EQ(q.dropped(), 2u);
  EXPECT_EQ(q.queued_total(), 5u);
  std::string f;
  std::vector<std::string> got;
  while (q.pop(f)) got.push_back(f);
  EXPECT_EQ(got, (std::vector<std::string>{"2", "3", "4"}));
}

TEST(FoxgloveWs, QueueSubscriptionsByChannel) {
  ClientQueue q(10);
  q.subscribe(1, 4);
  q.subscribe(2, 4);
  q.subscribe(3, 1);
  EXPECT_EQ(q.subscriptions_of(4), (std::vector<std::uint32_t>{1, 2}));
  q.unsubscribe(1);
  EXPECT_EQ(q.subscriptions_of(4), (std::vector<std::uint32_t>{2}));
  EXPECT_TRUE(q.subscriptions_of(9).empty());
}
