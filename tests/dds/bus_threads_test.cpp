// The bus across threads (DESIGN §7: vendor threads enqueue, the owner's loop receives): the memory bus and
// the Inbox behind both DDS backends, with writers on other threads. Run under ThreadSanitizer by
// `./run.sh test` (build/tsan); in the other trees they check delivery and order.
#include <gtest/gtest.h>

#include <atomic>
#include <map>
#include <thread>
#include <vector>

#include "../../dds/src/inbox.hpp"
#include "pursuit/dds/memory_bus.hpp"
#include "pursuit/dds/qos.hpp"

namespace proto = pursuit::protocol;
namespace d = pursuit::dds;
using std::chrono::seconds;

namespace {

constexpr std::uint32_t kWriters = 4;
constexpr std::uint32_t kPerWriter = 500;

proto::MoveIntentMsg intent(std::uint32_t agent, std::uint32_t tick) {
  proto::MoveIntentMsg m;
  m.agent_id = agent;
  m.tick = tick;
  return m;
}

// Every intent of every writer, each writer's in the order it wrote them.
void expectEveryIntentInOrder(const std::vector<d::Delivery>& received) {
  std::map<std::uint32_t, std::uint32_t> next;  // writer -> the tick expected next
  for (const d::Delivery& delivery : received) {
    const proto::Message& m = delivery.message;
    const auto& i = std::get<proto::MoveIntentMsg>(m);
    ASSERT_EQ(i.tick, next[i.agent_id]) << "writer " << i.agent_id;
    ++next[i.agent_id];
  }
  ASSERT_EQ(next.size(), kWriters);
  for (const auto& [writer, count] : next) EXPECT_EQ(count, kPerWriter) << "writer " << writer;
}

}  // namespace

TEST(MemoryBusThreads, DeliversEveryMessageOfConcurrentWritersInTheirOrder) {
  d::MemoryBusHub hub;
  auto reader = hub.connect(d::TopicSet{}.add(proto::Topic::kIntent));
  std::vector<std::unique_ptr<d::Bus>> writers;
  for (std::uint32_t w = 0; w < kWriters; ++w) writers.push_back(hub.connect(d::TopicSet{}));

  std::vector<std::thread> threads;
  for (std::uint32_t w = 0; w < kWriters; ++w)
    threads.emplace_back([&, w] {
      for (std::uint32_t t = 0; t < kPerWriter; ++t) (void)writers[w]->publish(intent(w, t));
    });
  std::vector<d::Delivery> received;
  const auto deadline = d::Clock::now() + seconds(30);
  while (received.size() < kWriters * kPerWriter && d::Clock::now() < deadline)
    reader->receiveAll(deadline, received);
  for (auto& t : threads) t.join();

  expectEveryIntentInOrder(received);
  EXPECT_EQ(hub.pending(), 0u);
}

TEST(MemoryBusThreads, EndpointsThatJoinAndLeaveWhileOthersPublishGetTheHistory) {
  d::MemoryBusHub hub;
  auto world = hub.connect(d::TopicSet{});
  std::atomic<bool> stop{false};
  std::thread publisher([&] {
    for (std::uint32_t tick = 0; !stop; ++tick) {
      proto::WorldStateMsg s;
      s.tick = tick;
      (void)world->publish(proto::Message(s));
    }
  });
  // Each late joiner first receives the transient-local history: the last state published before it joined.
  for (int k = 0; k < 200; ++k) {
    auto late = hub.connect(d::TopicSet{}.add(proto::Topic::kState));
    const auto m = late->receive(d::Clock::now() + seconds(10));
    ASSERT_TRUE(m.has_value());
    EXPECT_TRUE(std::holds_alternative<proto::WorldStateMsg>(*m->message));
  }
  stop = true;
  publisher.join();
}

TEST(InboxThreads, ThePopOfTheOwnersLoopGetsEveryBatchOfTheListenerThreads) {
  d::detail::Inbox inbox;
  std::vector<std::thread> listeners;
  for (std::uint32_t w = 0; w < kWriters; ++w)
    listeners.emplace_back([&, w] {
      std::vector<d::Delivery> batch;
      for (std::uint32_t t = 0; t < kPerWriter; ++t) {
        batch.push_back({proto::Message(intent(w, t)), {}});
        if (batch.size() == 7) inbox.pushAll(batch);  // a listener's whole take, then one wake-up
      }
      inbox.pushAll(batch);
    });
  std::vector<d::Delivery> received;
  const auto deadline = d::Clock::now() + seconds(30);
  while (received.size() < kWriters * kPerWriter && d::Clock::now() < deadline) {
    if (received.size() % 2 == 0) {
      if (auto m = inbox.pop(deadline)) received.push_back(std::move(*m));
    } else {
      inbox.popAll(deadline, received);
    }
  }
  for (auto& t : listeners) t.join();

  expectEveryIntentInOrder(received);
  EXPECT_FALSE(inbox.pop(d::Clock::now()).has_value());
}

// Depth: the memory bus queues like the DDS backends' Inbox, whose listeners take each sample off the
// vendor reader (qosOf(topic).reader_depth per key) at once: an endpoint that lags loses nothing.
TEST(MemoryBusDepth, AnEndpointThatLagsGetsEverySampleOfAKeyAsTheDdsInboxDoes) {
  d::MemoryBusHub hub;
  auto reader = hub.connect(d::TopicSet{}.add(proto::Topic::kIntent));
  auto writer = hub.connect(d::TopicSet{});
  const auto n = static_cast<std::uint32_t>(d::qosOf(proto::Topic::kIntent).reader_depth) + 5;
  for (std::uint32_t t = 0; t < n; ++t) ASSERT_TRUE(writer->publish(intent(1, t)).ok());
  std::vector<d::Delivery> received;
  EXPECT_EQ(reader->receiveAll(d::Clock::now(), received), n);
  for (std::uint32_t t = 0; t < received.size(); ++t)
    EXPECT_EQ(std::get<proto::MoveIntentMsg>(*received[t].message).tick, t);
}
