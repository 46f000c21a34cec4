#include "shaderlamps/core/parallel.h"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace shaderlamps {
namespace {

TEST(ParallelFor, VisitsEveryIndexOnce) {
  for (const size_t count : {1u, 3u, 4u, 63u, 64u, 1000u, 4321u}) {
    for (const int threads : {1, 2, 3, 8}) {
      std::vector<std::atomic<int>> visits(count);
      ParallelFor(count, threads, [&](size_t begin, size_t end) {
        ASSERT_LT(begin, end);
        ASSERT_LE(end, count);
        for (size_t i = begin; i < end; ++i) ++visits[i];
      });
      for (size_t i = 0; i < count; ++i)
        ASSERT_EQ(visits[i], 1) << count << " items, " << threads << " threads, item " << i;
    }
  }
}

// A few expensive items (one per projector) must spread over the threads: here each of the
// first two items waits until both have started, which they can only do on two threads.
TEST(ParallelFor, AFewItemsSpreadOverTheThreads) {
  std::mutex mutex;
  std::condition_variable both_started;
  int started = 0;
  bool together = true;
  ParallelFor(4, 2, [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      if (i >= 2) continue;
      std::unique_lock<std::mutex> lock(mutex);
      ++started;
      both_started.notify_all();
      if (!both_started.wait_for(lock, std::chrono::seconds(20), [&] { return started >= 2; }))
        together = false;
    }
  });
  EXPECT_TRUE(together) << "items 0 and 1 ran one after the other";
}

TEST(ParallelFor, RethrowsTheFirstException) {
  EXPECT_THROW(ParallelFor(100, 2,
                           [](size_t begin, size_t) {
                             if (begin == 0) throw std::runtime_error("item 0");
                           }),
               std::runtime_error);
}

}  // namespace
}  // namespace shaderlamps
