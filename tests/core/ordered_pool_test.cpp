// OrderedPool (cli/ordered_pool.h): results come back in submission order from any number of
// threads, a task's exception comes back in its place, and with 0 threads tasks run inline.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <stdexcept>
#include <thread>

#include "cli/ordered_pool.h"

namespace facemote::cli {
namespace {

TEST(OrderedPool, ResultsComeBackInSubmissionOrder) {
  for (unsigned threads : {0u, 1u, 4u}) {
    OrderedPool<int> pool(threads);
    for (int i = 0; i < 200; ++i) {
      pool.submit([i] {
        // Later tasks often finish first: the order is the pool's, not the workers'.
        std::this_thread::sleep_for(std::chrono::microseconds((200 - i) % 7 * 50));
        return i;
      });
    }
    EXPECT_EQ(pool.outstanding(), 200u);
    for (int i = 0; i < 200; ++i) EXPECT_EQ(pool.take(), i) << threads << " threads";
    EXPECT_EQ(pool.take(), std::nullopt);
  }
}

TEST(OrderedPool, ATasksExceptionComesBackInItsPlace) {
  OrderedPool<int> pool(3);
  for (int i = 0; i < 10; ++i) {
    pool.submit([i]() -> int {
      if (i == 4) throw std::runtime_error("task 4 failed");
      return i;
    });
  }
  for (int i = 0; i < 4; ++i) EXPECT_EQ(pool.take(), i);
  EXPECT_THROW(pool.take(), std::runtime_error);
  EXPECT_EQ(pool.take(), 5);  // the others are unaffected
}

TEST(OrderedPool, ZeroThreadsRunEachTaskInsideSubmit) {
  OrderedPool<std::thread::id> pool(0);
  pool.submit([] { return std::this_thread::get_id(); });
  EXPECT_EQ(pool.takeReady(), std::this_thread::get_id());
}

TEST(OrderedPool, DestroyingItDestroysEveryResultNotTaken) {
  std::atomic<int> ran{0};
  std::atomic<int> alive{0};
  {
    OrderedPool<std::shared_ptr<int>> pool(1);
    for (int i = 0; i < 100; ++i) {
      pool.submit([&] {
        ++ran;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        ++alive;
        return std::shared_ptr<int>(new int(0), [&](int* p) {
          --alive;
          delete p;
        });
      });
    }
    EXPECT_NE(pool.take(), std::nullopt);
    EXPECT_GE(ran.load(), 1);
  }
  EXPECT_EQ(alive.load(), 0);  // every result made, taken or not, was destroyed
}

}  // namespace
}  // namespace facemote::cli
