// parallelFor: every index exactly once, any thread count; exceptions come back to the caller.
#include "tangent/core/parallel_for.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace tangent {
namespace {

TEST(ParallelFor, EveryIndexOnceForAnyThreadCount) {
  for (int threads : {0, 1, 2, 3, 8, 64}) {
    std::vector<std::atomic<int>> hits(1000);
    parallelFor(hits.size(), threads, [&](std::size_t i) { hits[i]++; });
    for (std::size_t i = 0; i < hits.size(); ++i) ASSERT_EQ(hits[i].load(), 1) << "index " << i << " threads " << threads;
  }
}

TEST(ParallelFor, ZeroTasksRunsNothing) {
  int calls = 0;
  parallelFor(0, 4, [&](std::size_t) { ++calls; });
  EXPECT_EQ(calls, 0);
}

TEST(ParallelFor, UsesSeveralThreadsWhenAsked) {
  std::mutex m;
  std::set<std::thread::id> ids;
  std::atomic<int> arrived{0};
  // every task waits until two tasks have started, so one thread alone could not finish
  parallelFor(2, 2, [&](std::size_t) {
    arrived++;
    while (arrived.load() < 2) std::this_thread::yield();
    std::lock_guard<std::mutex> lock(m);
    ids.insert(std::this_thread::get_id());
  });
  EXPECT_EQ(ids.size(), 2u);
}

TEST(ParallelFor, FirstExceptionIsRethrownAfterAllThreadsFinish) {
  for (int threads : {1, 4}) {
    std::atomic<int> running{0};
    EXPECT_THROW(parallelFor(100, threads,
                             [&](std::size_t i) {
                               running++;
                               if (i == 10) throw std::runtime_error("task 10");
                               running--;
                             }),
                 std::runtime_error);
    // the throwing task never decremented; every other started task had finished when we returned
    EXPECT_EQ(running.load(), 1) << threads;
  }
}

}  // namespace
}  // namespace tangent
