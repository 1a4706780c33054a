// The view's web server (view::WebServer) over real sockets on 127.0.0.1: the page and /state.json, 404 and
// 405, bad requests, the addresses it parses and refuses, and its WebSockets: the snapshot then every frame
// in order, many clients, a stalled client (bounded memory, then a fresh snapshot), a client that vanishes,
// garbage, control messages and the messages it refuses, and a prompt stop. Every client operation has a
// deadline (its stream's timeout); conditions are polled with a deadline.
#include "pursuit/view/web_server.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/read.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <fstream>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "web_test_client.hpp"

namespace view = pursuit::view;
using namespace pursuit::view::test;

namespace {

const std::string kPage = "<!doctype html><title>pursuit</title><p>the page</p>\n";

// An HTTP/1.1 client on one connection (keep-alive).
class HttpClient {
 public:
  explicit HttpClient(std::uint16_t port) { EXPECT_FALSE(connect(io_, stream_, port)); }

  http::response<http::string_body> request(http::verb verb, std::string target) {
    http::request<http::empty_body> request{verb, target, 11};
    request.set(http::field::host, "127.0.0.1");
    http::response<http::string_body> response;
    stream_.expires_after(kDeadline);
    EXPECT_FALSE(await(io_, [&](auto handler) { http::async_write(stream_, request, std::move(handler)); }));
    EXPECT_FALSE(
        await(io_, [&](auto handler) { http::async_read(stream_, buffer_, response, std::move(handler)); }));
    return response;
  }

 private:
  net::io_context io_;
  beast::tcp_stream stream_{io_};
  beast::flat_buffer buffer_;
};

// Sends `bytes` on a fresh connection and returns what comes back before the server closes it.
std::string exchangeRaw(std::uint16_t port, const std::string& bytes) {
  net::io_context io;
  beast::tcp_stream stream(io);
  EXPECT_FALSE(connect(io, stream, port));
  stream.expires_after(kDeadline);
  await(io, [&](auto handler) { net::async_write(stream, net::buffer(bytes), std::move(handler)); });
  std::string reply;
  auto buffer = net::dynamic_buffer(reply);
  stream.expires_after(kDeadline);
  const auto error = await(io, [&](auto handler) { net::async_read(stream, buffer, std::move(handler)); });
  EXPECT_NE(error, beast::error::timeout) << "the server neither answered nor closed";
  return reply;
}

// Reads `count` messages and expects them to be `prefix`0, `prefix`1, ...
void expectSequence(WsClient& client, const std::string& prefix, int count) {
  for (int i = 0; i < count; ++i)
    ASSERT_EQ(client.read(), prefix + std::to_string(i)) << client.error().message();
}

struct Fixture : ::testing::Test {
  void start(view::WebServer::Hooks hooks = {}) {
    if (!hooks.snapshot) hooks.snapshot = [] { return std::string("snapshot"); };
    if (!hooks.state_json) hooks.state_json = [] { return std::string("{}"); };
    auto started = view::WebServer::start(view::Endpoint{"127.0.0.1", 0}, kPage, std::move(hooks));
    ASSERT_TRUE(started) << started.error().message;
    server = std::move(started).value();
    port = server->bound().port;
    ASSERT_NE(port, 0);
  }
  std::unique_ptr<view::WebServer> server;
  std::uint16_t port = 0;
};

}  // namespace

using WebServerHttp = Fixture;
using WebServerSocket = Fixture;

TEST_F(WebServerHttp, TheRootIsExactlyThePageAndNotCached) {
  start();
  HttpClient client(port);
  const auto response = client.request(http::verb::get, "/");
  EXPECT_EQ(response.result(), http::status::ok);
  EXPECT_EQ(response.body(), kPage);
  EXPECT_EQ(response[http::field::content_type], "text/html; charset=utf-8");
  EXPECT_EQ(response[http::field::cache_control], "no-store");
  EXPECT_TRUE(response.keep_alive());
}

TEST_F(WebServerHttp, StateJsonIsTheHooksTextAndFollowsIt) {
  std::mutex mutex;
  std::string state = R"({"tick":1})";
  start({.snapshot = {},
         .state_json =
             [&] {
               std::lock_guard lock(mutex);
               return state;
             },
         .control = {}});
  HttpClient client(port);
  auto response = client.request(http::verb::get, "/state.json");
  EXPECT_EQ(response.result(), http::status::ok);
  EXPECT_EQ(response.body(), R"({"tick":1})");
  EXPECT_EQ(response[http::field::content_type], "application/json");
  EXPECT_EQ(response[http::field::cache_control], "no-store");
  {
    std::lock_guard lock(mutex);
    state = R"({"tick":2})";
  }
  EXPECT_EQ(client.request(http::verb::get, "/state.json?t=5").body(), R"({"tick":2})");  // same connection
}

TEST_F(WebServerHttp, UnknownPathsAre404AndOtherMethods405) {
  start();
  HttpClient client(port);
  EXPECT_EQ(client.request(http::verb::get, "/nothing").result(), http::status::not_found);
  EXPECT_EQ(client.request(http::verb::get, "/ws").result(), http::status::not_found);  // no Upgrade
  const auto post = client.request(http::verb::post, "/");
  EXPECT_EQ(post.result(), http::status::method_not_allowed);
  EXPECT_EQ(post[http::field::allow], "GET");
  EXPECT_EQ(client.request(http::verb::delete_, "/state.json").result(), http::status::method_not_allowed);
  EXPECT_EQ(client.request(http::verb::get, "/").body(), kPage);  // the connection is still served
}

TEST_F(WebServerHttp, GarbageAndHugeRequestsAreRefusedAndTheServerGoesOn) {
  start();
  const char tls_hello[] = "\x16\x03\x01\x02\x00\x01\x00\x01\xfc\x03\x03 not http at all\r\n\r\n";
  const std::string garbage(tls_hello, sizeof tls_hello - 1);
  const std::string huge = "GET / HTTP/1.1\r\nHost: x\r\nX-Big: " + std::string(1 << 20, 'a') + "\r\n\r\n";
  const std::string big_body =
      "POST / HTTP/1.1\r\nHost: x\r\nContent-Length: 1000000\r\n\r\n" + std::string(100000, 'b');
  for (const auto& bytes :
       {garbage, huge, big_body, std::string("GET / HTTP/1.1\r\nHost: x\r\nContent-Length: zz\r\n\r\n")}) {
    const auto reply = exchangeRaw(port, bytes);
    EXPECT_TRUE(reply.empty() || reply.rfind("HTTP/1.1 400", 0) == 0) << reply.substr(0, 80);
  }
  EXPECT_EQ(exchangeRaw(port, "garbage garbage garbage\r\n\r\n").substr(0, 12), "HTTP/1.1 400");
  HttpClient client(port);
  EXPECT_EQ(client.request(http::verb::get, "/").body(), kPage);
}

TEST(ParseEndpoint, ReadsAPortAnAddressOrBoth) {
  const auto parsed = [](std::string_view text) {
    auto endpoint = view::parseEndpoint(text);
    EXPECT_TRUE(endpoint) << text << ": " << endpoint.error().message;
    return endpoint ? endpoint.value().text() : std::string();
  };
  EXPECT_EQ(parsed("8080"), "127.0.0.1:8080");
  EXPECT_EQ(parsed("0"), "127.0.0.1:0");
  EXPECT_EQ(parsed("65535"), "127.0.0.1:65535");
  EXPECT_EQ(parsed("0.0.0.0:80"), "0.0.0.0:80");
  EXPECT_EQ(parsed("localhost:9000"), "127.0.0.1:9000");
  EXPECT_EQ(parsed("[::1]:8080"), "[::1]:8080");
  EXPECT_EQ(parsed("[::]:1"), "[::]:1");
  EXPECT_EQ(parsed("[0:0:0:0:0:0:0:1]:7"), "[::1]:7");
  EXPECT_EQ(view::parseEndpoint("[::1]:8080").value().host, "::1");
}

TEST(ParseEndpoint, NamesWhatIsWrong) {
  const auto error = [](std::string_view text) {
    auto endpoint = view::parseEndpoint(text);
    EXPECT_FALSE(endpoint) << text;
    return endpoint ? std::string() : endpoint.error().message;
  };
  const std::string port_rule = "the port must be a number from 0 to 65535";
  EXPECT_EQ(error("abc"), "--serve 'abc': " + port_rule);
  EXPECT_EQ(error("999999"), "--serve '999999': " + port_rule);
  EXPECT_EQ(error("65536"), "--serve '65536': " + port_rule);
  EXPECT_EQ(error(""), "--serve '': " + port_rule);
  EXPECT_EQ(error("-1"), "--serve '-1': " + port_rule);
  EXPECT_EQ(error("127.0.0.1:"), "--serve '127.0.0.1:': " + port_rule);
  EXPECT_EQ(error("1.2.3:80"), "--serve '1.2.3:80': '1.2.3' is not an IPv4 or IPv6 address");
  EXPECT_EQ(error("example.com:80"),
            "--serve 'example.com:80': 'example.com' is not an IPv4 or IPv6 address");
  EXPECT_EQ(error("::1:80"), "--serve '::1:80': an IPv6 address goes in brackets, as in [::1]:8080");
  EXPECT_EQ(error("[::1]"), "--serve '[::1]': a port must follow the address, as in [::1]:8080");
  EXPECT_EQ(error("[::1:80"), "--serve '[::1:80': the IPv6 address has no closing ']'");
  EXPECT_EQ(error("[1.2.3.4]:80"),
            "--serve '[1.2.3.4]:80': '1.2.3.4' is IPv4: brackets are for IPv6 addresses only");
  EXPECT_EQ(error("[zz]:80"), "--serve '[zz]:80': 'zz' is not an IPv6 address");
  EXPECT_EQ(error(":80"), "--serve ':80': no host before ':' (leave out the ':' for 127.0.0.1)");
}

TEST_F(WebServerHttp, ABusyPortOrAForeignAddressIsNamed) {
  start();
  const auto second = view::WebServer::start(view::Endpoint{"127.0.0.1", port}, kPage, {});
  ASSERT_FALSE(second);
  EXPECT_EQ(second.error().message, "127.0.0.1:" + std::to_string(port) + " is in use by another program");
  // 192.0.2.1 is TEST-NET-1 (RFC 5737), never an address of this machine.
  const auto foreign = view::WebServer::start(view::Endpoint{"192.0.2.1", 8080}, kPage, {});
  ASSERT_FALSE(foreign);
  EXPECT_EQ(foreign.error().message, "192.0.2.1:8080: not an address of this machine");
}

TEST_F(WebServerSocket, GetsTheSnapshotFirstThenEveryFrameInOrder) {
  std::atomic<int> snapshots{0};
  start({.snapshot = [&] { return "snapshot " + std::to_string(++snapshots); },
         .state_json = {},
         .control = {}});
  WsClient client(port);
  EXPECT_EQ(client.read(), "snapshot 1");
  EXPECT_EQ(server->connections(), 1u);
  for (int i = 0; i < 50; ++i) server->publish("frame " + std::to_string(i));
  expectSequence(client, "frame ", 50);
  // The root upgrades too; a subprotocol offered that the server does not speak is not chosen (the
  // Foxglove ones are: web_foxglove_test.cpp).
  WsClient root(port, "/", "chat.example.v1");
  EXPECT_EQ(root.read(), "snapshot 2");
  EXPECT_EQ(root.handshake().count(http::field::sec_websocket_protocol), 0u);
  server->publish("both");
  EXPECT_EQ(client.read(), "both");
  EXPECT_EQ(root.read(), "both");
  EXPECT_EQ(server->connections(), 2u);
  EXPECT_EQ(server->resyncs(), 0u);
}

TEST_F(WebServerSocket, TwentyClientsReceiveEveryFrameFromManyPublishers) {
  start();
  std::vector<std::unique_ptr<WsClient>> clients;
  for (int i = 0; i < 20; ++i) {
    clients.push_back(std::make_unique<WsClient>(port));
    ASSERT_EQ(clients.back()->read(), "snapshot");
  }
  ASSERT_TRUE(waitFor([&] { return server->connections() == 20; }));
  std::vector<std::thread> publishers;
  for (int t = 0; t < 4; ++t)
    publishers.emplace_back([&, t] {
      for (int i = 0; i < 25; ++i) server->publish(std::to_string(t) + ":" + std::to_string(i));
    });
  for (auto& publisher : publishers) publisher.join();
  for (auto& client : clients) {
    std::vector<int> next(4, 0);  // each publisher's frames arrive in the order it published them
    for (int n = 0; n < 100; ++n) {
      const auto message = client->read();
      ASSERT_TRUE(message) << client->error().message();
      const int t = (*message)[0] - '0';
      ASSERT_EQ(*message, std::to_string(t) + ":" + std::to_string(next[t]++));
    }
  }
  EXPECT_EQ(server->resyncs(), 0u);
}

TEST_F(WebServerSocket, AStalledClientCostsBoundedMemoryThenGetsASnapshot) {
  std::atomic<int> snapshots{0};
  start({.snapshot = [&] { return "snapshot " + std::to_string(++snapshots); },
         .state_json = {},
         .control = {}});
  WsClient stalled(port);
  ASSERT_EQ(stalled.read(), "snapshot 1");
  std::ofstream("/proc/self/clear_refs") << "5";  // resets VmHWM where the kernel allows it
  const auto before = peakResidentKiB();
  constexpr int kFrames = 10000;
  constexpr std::size_t kFrameBytes = 64 * 1024;  // 640 MiB in all
  for (int i = 0; i < kFrames; ++i) {
    std::string frame(kFrameBytes, 'x');
    const auto label = "frame " + std::to_string(i) + " ";
    frame.replace(0, label.size(), label);
    server->publish(std::move(frame));
  }
  ASSERT_TRUE(waitFor([&] { return server->resyncs() > 0; }));
  if (kFreedMemoryIsReused) {
    EXPECT_LT(peakResidentKiB() - before, 160 * 1024) << "KiB more at the peak";
  }
  // Reading again: what was in flight, in order, then a fresh snapshot, then the frames published after it
  // was taken, in order, if the server was still taking the 10,000 in (and more snapshots if the client
  // fell behind again). "after k" is published after them all, again at each snapshot (a resync may have
  // dropped it): once one arrives, every frame has been taken in, and what follows is what is published.
  int last = -1, received = 0, afters = 0;
  const auto readFrames = [&] {  // the "frame N" messages, in order; returns the first other message
    std::optional<std::string> message;
    while ((message = stalled.read()) && message->rfind("frame ", 0) == 0) {
      const int number = std::stoi(message->substr(6));
      EXPECT_GT(number, last);
      last = number;
      ++received;
    }
    EXPECT_TRUE(message) << stalled.error().message();
    return message.value_or("");
  };
  EXPECT_EQ(readFrames(), "snapshot 2");
  for (std::string message; message.rfind("after ", 0) != 0;) {
    server->publish("after " + std::to_string(afters++));
    message = readFrames();
    ASSERT_TRUE(message.rfind("after ", 0) == 0 || message.rfind("snapshot ", 0) == 0) << message;
  }
  server->publish("last");
  std::optional<std::string> message;
  while ((message = stalled.read()) && message->rfind("after ", 0) == 0) {
  }
  EXPECT_EQ(message, "last");
  EXPECT_LT(received, kFrames);
  EXPECT_EQ(snapshots.load(), 1 + server->resyncs());
}

TEST_F(WebServerSocket, AClientThatVanishesMidStreamLeavesTheOthersReceiving) {
  start();
  WsClient first(port), vanishing(port), last(port);
  for (auto* client : {&first, &vanishing, &last}) ASSERT_EQ(client->read(), "snapshot");
  for (int i = 0; i < 100; ++i) {
    server->publish(std::string(4096, 'a') + std::to_string(i));
    if (i == 50) {  // a reset, not a close: as if the process died
      vanishing.socket().set_option(net::socket_base::linger(true, 0));
      vanishing.socket().close();
    }
  }
  expectSequence(first, std::string(4096, 'a'), 100);
  expectSequence(last, std::string(4096, 'a'), 100);
  EXPECT_TRUE(waitFor([&] { return server->connections() == 2; }));
}

TEST_F(WebServerSocket, GarbageOnAnOpenSocketClosesOnlyThatConnection) {
  start();
  WsClient good(port), bad(port);
  ASSERT_EQ(good.read(), "snapshot");
  ASSERT_EQ(bad.read(), "snapshot");
  const char garbage[] = "\xff\xff\xff\xff not a websocket frame \x00\x01\x02";
  net::write(bad.socket(), net::buffer(garbage, sizeof garbage - 1));
  EXPECT_FALSE(bad.read());
  EXPECT_TRUE(waitFor([&] { return server->connections() == 1; }));
  server->publish("still here");
  EXPECT_EQ(good.read(), "still here");
}

TEST_F(WebServerSocket, ControlMessagesReachTheHookAndOthersAreRefused) {
  std::mutex mutex;
  std::vector<std::string> received;
  start({.snapshot = {}, .state_json = {}, .control = [&](const std::string& text) {
           std::lock_guard lock(mutex);
           received.push_back(text);
         }});
  const auto count = [&] {
    std::lock_guard lock(mutex);
    return received.size();
  };
  WsClient page(port);
  ASSERT_EQ(page.read(), "snapshot");
  EXPECT_FALSE(page.write(R"({"op":"pause"})"));
  EXPECT_FALSE(page.write(std::string(4096, 'c')));  // the longest allowed
  ASSERT_TRUE(waitFor([&] { return count() == 2; }));
  EXPECT_EQ(received[0], R"({"op":"pause"})");
  EXPECT_EQ(received[1], std::string(4096, 'c'));
  EXPECT_FALSE(page.write(std::string(4097, 'c')));
  EXPECT_FALSE(page.read());
  EXPECT_EQ(page.reason().code, websocket::close_code::policy_error);
  WsClient binary(port);
  ASSERT_EQ(binary.read(), "snapshot");
  EXPECT_FALSE(binary.write("\x01\x02", true));
  EXPECT_FALSE(binary.read());
  EXPECT_EQ(binary.reason().code, websocket::close_code::policy_error);
  EXPECT_TRUE(waitFor([&] { return server->connections() == 0; }));
  EXPECT_EQ(count(), 2u);
}

TEST_F(WebServerSocket, DestroyingWithConnectedAndStalledClientsReturnsPromptly) {
  start();
  WsClient reading(port), stalled(port);
  ASSERT_EQ(reading.read(), "snapshot");
  HttpClient idle(port);  // an open keep-alive connection
  net::io_context io;
  beast::tcp_stream half(io);  // half a request
  ASSERT_FALSE(connect(io, half, port));
  net::write(half.socket(), net::buffer(std::string("GET / HTTP/1.1\r\nHost:")));
  for (int i = 0; i < 200; ++i) server->publish(std::string(64 * 1024, 'z'));  // fills the stalled socket
  ASSERT_TRUE(waitFor([&] { return server->connections() == 2; }));
  const auto t0 = std::chrono::steady_clock::now();
  server.reset();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 900ms);  // within the grace: every session ended
  std::optional<std::string> message;
  while ((message = reading.read())) {
  }  // what was sent, then the end
  EXPECT_NE(reading.error(), beast::error::timeout);
}
