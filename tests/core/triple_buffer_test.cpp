// TripleBuffer: the newest value, never a torn one, from a producer and a consumer on their own
// threads. (That neither side allocates: tests/constraints/kinematics_alloc_test.cpp.)
#include "tangent/core/triple_buffer.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

namespace tangent {
namespace {

TEST(TripleBuffer, LatestIsTheInitialValueUntilAPublish) {
  TripleBuffer<int> buffer(7);
  EXPECT_FALSE(buffer.fresh());
  EXPECT_EQ(buffer.latest(), 7);
  buffer.writeSlot() = 8;
  EXPECT_EQ(buffer.latest(), 7);  // written, not published
  buffer.publish();
  EXPECT_TRUE(buffer.fresh());
  EXPECT_EQ(buffer.latest(), 8);
  EXPECT_FALSE(buffer.fresh());
  EXPECT_EQ(buffer.latest(), 8);  // nothing newer: the same value again
}

TEST(TripleBuffer, UnreadValuesAreOverwrittenNotQueued) {
  TripleBuffer<int> buffer(0);
  for (int v = 1; v <= 5; ++v) {
    buffer.writeSlot() = v;
    buffer.publish();
  }
  EXPECT_EQ(buffer.latest(), 5);
  buffer.writeSlot() = 6;
  buffer.publish();
  buffer.writeSlot() = 7;
  buffer.publish();
  EXPECT_EQ(buffer.latest(), 7);
}

TEST(TripleBuffer, TheConsumersValueStaysPutWhileTheProducerPublishes) {
  TripleBuffer<int> buffer(0);
  buffer.writeSlot() = 1;
  buffer.publish();
  const int& held = buffer.latest();
  ASSERT_EQ(held, 1);
  for (int v = 2; v < 100; ++v) {
    buffer.writeSlot() = v;  // never the slot the consumer holds
    buffer.publish();
    EXPECT_EQ(held, 1);
  }
  EXPECT_EQ(buffer.latest(), 99);
}

TEST(TripleBuffer, TheSlotGivenBackHoldsAnOlderValue) {
  // the producer must rewrite what it uses: the slot after publish() is not the last value
  TripleBuffer<int> buffer(0);
  buffer.writeSlot() = 1;
  buffer.publish();
  EXPECT_NE(buffer.writeSlot(), 1);
}

// A snapshot of 512 numbers, all equal to its sequence number: a torn read would mix two.
struct Snapshot {
  std::uint64_t sequence = 0;
  std::vector<std::uint64_t> values = std::vector<std::uint64_t>(512, 0);
};

TEST(TripleBuffer, AConsumerOnAnotherThreadSeesWholeValuesInOrder) {
  TripleBuffer<Snapshot> buffer{Snapshot{}};
  // the producer goes on until the consumer has seen 200 different values, so that the two
  // overlap however the threads are scheduled
  constexpr std::uint64_t kPublishes = 20000, kChanges = 200;
  std::atomic<std::uint64_t> changes{0}, published{0};
  std::atomic<bool> done{false};
  std::thread producer([&] {
    std::uint64_t s = 0;
    while (s < kPublishes || changes.load(std::memory_order_relaxed) < kChanges) {
      Snapshot& slot = buffer.writeSlot();
      slot.sequence = ++s;
      for (auto& v : slot.values) v = s;
      buffer.publish();
    }
    published.store(s, std::memory_order_relaxed);
    done.store(true, std::memory_order_release);
  });
  std::uint64_t last = 0, torn = 0, backwards = 0;
  bool finished = false;
  while (!finished) {
    finished = done.load(std::memory_order_acquire);  // one more read after the last publish
    const Snapshot& s = buffer.latest();
    for (const auto v : s.values) torn += v != s.sequence ? 1 : 0;
    backwards += s.sequence < last ? 1 : 0;
    if (s.sequence != last) changes.fetch_add(1, std::memory_order_relaxed);
    last = s.sequence;
  }
  producer.join();
  EXPECT_EQ(torn, 0u);
  EXPECT_EQ(backwards, 0u);
  EXPECT_EQ(last, published.load());  // the newest, once the producer is done
  EXPECT_GE(changes.load(), kChanges);
}

}  // namespace
}  // namespace tangent
