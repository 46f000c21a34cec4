#include "shaderlamps/core/progress.h"

#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "shaderlamps/core/logging.h"

namespace shaderlamps {
namespace {

TEST(ProgressReporter, FormatsRateAndEta) {
  const std::string line = ProgressReporter::FormatLine("rays", 250, 1000, 2.0, false);
  EXPECT_EQ(line, "rays  25% 250/1000  125/s  ETA 6s");
  const std::string done = ProgressReporter::FormatLine("rays", 1000, 1000, 4.0, true);
  EXPECT_NE(done.find("[##############################]"), std::string::npos) << done;
  EXPECT_NE(done.find("in 4s"), std::string::npos) << done;
}

TEST(ProgressReporter, CountsFromSeveralThreadsQuietly) {
  SetLogLevel(LogLevel::kWarning);
  ProgressReporter progress("work", 4000);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&] {
      for (int i = 0; i < 1000; ++i) progress.Advance();
    });
  }
  for (auto& thread : threads) thread.join();
  EXPECT_EQ(progress.done(), 4000);
  SetLogLevel(LogLevel::kInfo);
}

}  // namespace
}  // namespace shaderlamps
