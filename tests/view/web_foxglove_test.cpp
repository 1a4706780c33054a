// The Foxglove WebSocket protocol of the view's web server over real sockets on 127.0.0.1: either
// subprotocol is answered with the one offered; serverInfo then advertise of the 11 channels; a
// subscription begins with the latched message and goes on with the live ones as Message Data frames of its
// id; wrong speech gets status errors and the session goes on; a binary or oversize message gets a status
// error and a policy close; a client that does not read costs bounded memory and is told it lost messages;
// the page's WebSocket is unchanged beside them. Conditions are polled with a deadline.
#include <gtest/gtest.h>

#include <cstring>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pursuit/view/channels.hpp"
#include "pursuit/view/web_server.hpp"
#include "web_test_client.hpp"

namespace view = pursuit::view;
using namespace pursuit::view::test;
using nlohmann::json;

namespace {

// A Message Data frame as read: opcode, subscription id, log time, payload.
struct Data {
  int opcode = -1;
  std::uint32_t subscription = 0;
  std::uint64_t log_time_ns = 0;
  std::string payload;
};

Data parseData(const std::string& frame) {
  Data d;
  if (frame.size() < 13) return d;
  d.opcode = static_cast<unsigned char>(frame[0]);
  std::memcpy(&d.subscription, frame.data() + 1, 4);  // little endian: this machine's order
  std::memcpy(&d.log_time_ns, frame.data() + 5, 8);
  d.payload = frame.substr(13);
  return d;
}

// A Foxglove client: the handshake, then serverInfo and advertise read and checked.
class Fox : public WsClient {
 public:
  explicit Fox(std::uint16_t port, const std::string& offered = "foxglove.websocket.v1")
      : WsClient(port, "/", offered) {
    info = readJson();
    advertised = readJson();
  }
  json readJson() {
    const auto text = read();
    if (!text || gotBinary()) return {};
    return json::parse(*text, nullptr, false);
  }
  Data readData() {
    const auto frame = read();
    EXPECT_TRUE(frame && gotBinary()) << (frame ? *frame : error().message());
    return frame && gotBinary() ? parseData(*frame) : Data{};
  }
  void subscribe(std::uint32_t id, std::uint32_t channel) {
    EXPECT_FALSE(
        write(json{{"op", "subscribe"}, {"subscriptions", {{{"id", id}, {"channelId", channel}}}}}.dump()));
  }
  // A status message of `level` whose message contains `words`.
  void expectStatus(int level, const std::string& words) {
    const json status = readJson();
    EXPECT_EQ(status.value("op", ""), "status") << status.dump();
    EXPECT_EQ(status.value("level", -1), level) << status.dump();
    EXPECT_NE(status.value("message", "").find(words), std::string::npos) << status.dump();
  }
  json info, advertised;
};

view::ChannelMessage message(std::uint16_t channel, std::uint64_t ns, std::string data) {
  return {channel, ns, ns, std::move(data)};
}

struct FoxFixture : ::testing::Test {
  void SetUp() override {
    auto started = view::WebServer::start(view::Endpoint{"127.0.0.1", 0}, "<p>page</p>",
                                          {[] { return std::string("snapshot"); }, {}, {}});
    ASSERT_TRUE(started) << started.error().message;
    server = std::move(started).value();
    port = server->bound().port;
  }
  std::unique_ptr<view::WebServer> server;
  std::uint16_t port = 0;
};
using WebFoxglove = FoxFixture;

}  // namespace

TEST_F(WebFoxglove, EitherSubprotocolIsAnsweredWithTheOneOfferedThenServerInfoAndAdvertise) {
  for (const std::string offered : {"foxglove.websocket.v1", "foxglove.sdk.v1", "chat.v2, foxglove.sdk.v1"}) {
    Fox client(port, offered);
    const std::string chosen = offered.substr(offered.rfind(' ') + 1);
    EXPECT_EQ(client.handshake()[http::field::sec_websocket_protocol], chosen);
    EXPECT_EQ(client.info.value("op", ""), "serverInfo");
    EXPECT_EQ(client.info.value("name", ""), "pursuit view");
    EXPECT_EQ(client.info["capabilities"], json::array());
    EXPECT_TRUE(client.info["sessionId"].is_string());
    EXPECT_TRUE(client.info["metadata"]["vendor"].is_string());
    ASSERT_EQ(client.advertised.value("op", ""), "advertise");
    const json& list = client.advertised["channels"];
    ASSERT_EQ(list.size(), 11u);
    for (std::size_t i = 0; i < list.size(); ++i) {
      const json& c = list[i];
      EXPECT_EQ(c["id"], i + 1);
      EXPECT_EQ(c["topic"], view::channels()[i].topic);
      EXPECT_FALSE(c.value("schema", "").empty()) << c["topic"];
      EXPECT_FALSE(c.value("schemaName", "").empty()) << c["topic"];
      const std::string encoding = c.value("schemaEncoding", "");
      EXPECT_TRUE(encoding == "omgidl" || encoding == "jsonschema") << encoding;
      if (encoding == "jsonschema") {
        EXPECT_FALSE(json::parse(c.value("schema", ""), nullptr, false).is_discarded());
      }
    }
  }
  EXPECT_TRUE(waitFor([&] { return server->foxgloveClients() == 0; }));
}

TEST_F(WebFoxglove, ASubscriptionBeginsWithTheLatchedMessageThenTheLiveOnes) {
  const std::uint16_t map = view::channelOf(pursuit::protocol::Topic::kMap);
  const std::uint16_t state = view::channelOf(pursuit::protocol::Topic::kState);
  server->publishMessage(message(map, 100, "the map"));
  server->publishMessage(message(state, 200, "state 0"));
  server->publishMessage(message(state, 201, "state 1"));
  Fox client(port);
  ASSERT_TRUE(waitFor([&] { return server->foxgloveClients() == 1; }));
  client.subscribe(7, map);
  Data latched = client.readData();
  EXPECT_EQ(latched.opcode, 1);
  EXPECT_EQ(latched.subscription, 7u);
  EXPECT_EQ(latched.log_time_ns, 100u);
  EXPECT_EQ(latched.payload, "the map");
  client.subscribe(9, state);
  EXPECT_EQ(client.readData().payload, "state 1");  // the latest only
  for (int i = 2; i < 50; ++i) server->publishMessage(message(state, 200 + i, "state " + std::to_string(i)));
  server->publishMessage(message(view::channelOf(view::Derived::kGrid), 300, "not subscribed"));
  server->publishMessage(message(map, 400, "a new map"));
  for (int i = 2; i < 50; ++i) {
    const Data d = client.readData();
    ASSERT_EQ(d.payload, "state " + std::to_string(i));
    EXPECT_EQ(d.subscription, 9u);
    EXPECT_EQ(d.log_time_ns, 200u + i);
  }
  const Data next = client.readData();
  EXPECT_EQ(next.payload, "a new map");
  EXPECT_EQ(next.subscription, 7u);
  // Unsubscribed: nothing more of that channel.
  EXPECT_FALSE(client.write(R"({"op":"unsubscribe","subscriptionIds":[9,12345]})"));
  client.expectStatus(2, "no subscription 12345");  // so 9 is gone
  server->publishMessage(message(state, 500, "after"));
  server->publishMessage(message(map, 600, "last"));
  EXPECT_EQ(client.readData().payload, "last");
}

TEST_F(WebFoxglove, WrongSpeechIsAnsweredWithStatusErrorsAndTheSessionGoesOn) {
  Fox client(port);
  const auto send = [&](const std::string& text) { EXPECT_FALSE(client.write(text)); };
  send(R"({"op":"dance"})");
  client.expectStatus(2, "unknown op 'dance'");
  send("{not json");
  client.expectStatus(2, "not JSON");
  send(R"([1,2])");
  client.expectStatus(2, "\"op\"");
  send(R"({"op":"subscribe"})");
  client.expectStatus(2, "\"subscriptions\"");
  send(R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})");
  client.expectStatus(2, "subscriptions[0]");
  send(R"({"op":"advertise","channels":[]})");
  client.expectStatus(2, "clientPublish");
  client.subscribe(1, 2);
  client.subscribe(1, 3);
  client.expectStatus(2, "subscription id 1 is already in use");
  client.subscribe(2, 2);
  client.expectStatus(2, "channel 2 is already subscribed as subscription 1");
  client.subscribe(3, 99);
  client.expectStatus(2, "no channel 99");
  send(R"({"op":"unsubscribe","subscriptionIds":[42]})");
  client.expectStatus(2, "no subscription 42");
  send(R"({"op":"unsubscribe"})");
  client.expectStatus(2, "\"subscriptionIds\"");
  // Still served: subscription 1 (channel 2) gets its messages.
  server->publishMessage(message(2, 5, "still here"));
  const Data d = client.readData();
  EXPECT_EQ(d.subscription, 1u);
  EXPECT_EQ(d.payload, "still here");
  EXPECT_EQ(server->foxgloveClients(), 1u);
}

TEST_F(WebFoxglove, ABinaryOrOversizeMessageIsAnsweredThenClosedAsAPolicyViolation) {
  for (const bool binary : {true, false}) {
    Fox client(port);
    EXPECT_FALSE(client.write(binary ? std::string("\x01\0\0\0\0", 5) : std::string(70 * 1024, 'x'), binary));
    client.expectStatus(2, binary ? "binary" : "more than 65536 bytes");
    EXPECT_FALSE(client.read());
    EXPECT_EQ(client.error(), websocket::error::closed) << client.error().message();
    EXPECT_EQ(client.reason().code, websocket::close_code::policy_error);
  }
  Fox after(port);  // the server goes on
  EXPECT_EQ(after.info.value("op", ""), "serverInfo");
  EXPECT_TRUE(waitFor([&] { return server->foxgloveClients() == 1; }));
}

TEST_F(WebFoxglove, AClientThatDoesNotReadCostsBoundedMemoryAndIsToldOfTheLoss) {
  const std::uint16_t state = view::channelOf(pursuit::protocol::Topic::kState);
  Fox stalled(port);
  Fox reader(port);
  stalled.subscribe(1, state);
  reader.subscribe(1, state);
  ASSERT_TRUE(waitFor([&] { return server->foxgloveClients() == 2; }));
  std::ofstream("/proc/self/clear_refs") << "5";
  const auto before = peakResidentKiB();
  constexpr int kMessages = 10000;
  const std::string payload(64 * 1024, 'x');  // 640 MiB in all
  for (int i = 0; i < kMessages; ++i) server->publishMessage(message(state, i + 1, payload));
  server->publishMessage(message(state, kMessages + 1, "last"));
  // The reader reads on: it sees "last" (what it lost in between is told in a warning).
  for (;;) {
    const auto frame = reader.read();
    ASSERT_TRUE(frame) << reader.error().message();
    if (reader.gotBinary() && parseData(*frame).payload == "last") break;
  }
  if (kFreedMemoryIsReused) {
    EXPECT_LT(peakResidentKiB() - before, 200 * 1024) << "KiB more at the peak";
  }
  int received = 0;
  bool warned = false;
  for (;;) {
    const auto frame = stalled.read();
    ASSERT_TRUE(frame) << stalled.error().message();
    if (!stalled.gotBinary()) {
      const json status = json::parse(*frame);
      EXPECT_EQ(status["level"], 1) << *frame;
      warned = true;
      continue;
    }
    if (parseData(*frame).payload == "last") break;
    ++received;
  }
  EXPECT_TRUE(warned);
  EXPECT_LT(received, kMessages);
}

TEST_F(WebFoxglove, ThePagesWebSocketIsUnchangedBesideThem) {
  Fox fox(port);
  fox.subscribe(1, 1);
  WsClient page(port, "/ws");
  EXPECT_EQ(page.read(), "snapshot");
  EXPECT_EQ(page.handshake().count(http::field::sec_websocket_protocol), 0u);
  ASSERT_TRUE(waitFor([&] { return server->connections() == 1 && server->foxgloveClients() == 1; }));
  server->publishMessage(message(1, 1, "for foxglove"));
  server->publish("for the page");
  EXPECT_EQ(page.read(), "for the page");
  EXPECT_FALSE(page.gotBinary());
  EXPECT_EQ(fox.readData().payload, "for foxglove");
}

TEST_F(WebFoxglove, StopsPromptlyWithClientsConnected) {
  Fox a(port), b(port);
  a.subscribe(1, 1);
  b.subscribe(1, 1);
  for (int i = 0; i < 1000; ++i) server->publishMessage(message(1, i, std::string(1024, 'y')));
  const auto start = std::chrono::steady_clock::now();
  server.reset();
  EXPECT_LT(std::chrono::steady_clock::now() - start, 3s);
}
