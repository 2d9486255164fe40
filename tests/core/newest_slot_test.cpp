// newest_slot.hpp: the consumer only ever sees newer values, every value is either taken or counted
// as skipped, close() ends a waiting consumer, and take() times out. Run under ThreadSanitizer by
// tools/tsan.sh.
#include "tangent/core/newest_slot.hpp"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

namespace tangent {
namespace {

TEST(NewestSlot, KeepsOnlyTheNewestAndCountsTheRest) {
  NewestSlot<int> slot;
  slot.put(1);
  slot.put(2);
  slot.put(3);
  EXPECT_EQ(slot.take(0), 3);
  EXPECT_EQ(slot.skipped(), 2);
  EXPECT_FALSE(slot.take(0.01).has_value()) << "empty: times out";
  slot.put(4);
  slot.close();
  EXPECT_EQ(slot.take(), 4) << "what is left after close()";
  EXPECT_FALSE(slot.take().has_value()) << "closed and empty: at once";
}

TEST(NewestSlot, AConsumerOnAnotherThreadSeesIncreasingValuesAndNothingIsLost) {
  NewestSlot<std::vector<long>> slot;  // a value with heap storage, so that a torn move would show
  constexpr long kCount = 20000;
  std::vector<long> seen;
  std::thread consumer([&] {
    while (auto v = slot.take()) {
      ASSERT_EQ(v->size(), 3u);
      ASSERT_EQ((*v)[0] + 1, (*v)[1]);
      ASSERT_EQ((*v)[1] + 1, (*v)[2]);
      seen.push_back((*v)[0]);
    }
  });
  for (long i = 0; i < kCount; ++i) slot.put(std::vector<long>{i, i + 1, i + 2});
  slot.close();
  consumer.join();
  ASSERT_FALSE(seen.empty());
  for (std::size_t i = 1; i < seen.size(); ++i) EXPECT_LT(seen[i - 1], seen[i]);
  EXPECT_EQ(seen.back(), kCount - 1) << "the last value is never skipped";
  EXPECT_EQ(static_cast<long>(seen.size()) + slot.skipped(), kCount);
  EXPECT_EQ(slot.put_count(), kCount);
}

}  // namespace
}  // namespace tangent
