// forEachItem runs every item exactly once on any number of threads, and a failure comes out as
// the one a loop in order would have thrown.
#include "core_cpu/parallel_items.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

namespace facemote {
namespace {

TEST(ForEachItem, RunsEveryItemOnceOnAnyThreads) {
  for (const unsigned threads : {0u, 1u, 2u, 7u}) {
    for (const std::size_t count :
         {std::size_t{0}, std::size_t{1}, std::size_t{5}, std::size_t{1000}}) {
      std::vector<std::atomic<int>> runs(count);
      forEachItem(count, threads, [&](std::size_t i) { ++runs[i]; });
      for (std::size_t i = 0; i < count; ++i) {
        ASSERT_EQ(runs[i], 1) << "item " << i << " of " << count << ", threads " << threads;
      }
    }
  }
}

TEST(ForEachItem, RethrowsTheLowestFailedItemAsALoopInOrderWould) {
  for (const unsigned threads : {1u, 2u, 4u}) {
    for (int round = 0; round < 20; ++round) {
      std::atomic<int> ran{0};
      try {
        forEachItem(200, threads, [&](std::size_t i) {
          ++ran;
          if (i == 37 || i == 38 || i == 150) throw std::runtime_error(std::to_string(i));
        });
        FAIL() << "nothing thrown";
      } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "37") << "threads " << threads;
      }
      EXPECT_GE(ran, 38);  // every item up to the first failure ran
    }
  }
}

}  // namespace
}  // namespace facemote
