// The viewer's driver lock (app/worker/driver_lock.h): whoever asks first gets it first, and a
// holder that yields lets a waiting thread draw before it goes on.
#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "app/worker/driver_lock.h"

namespace {

using namespace std::chrono_literals;

class DriverLockTest : public testing::Test {
 protected:
  void SetUp() override { rad::app::DriverLock::configure_for("llvmpipe"); }
  void TearDown() override { rad::app::DriverLock::configure_for("a GPU"); }
};

TEST_F(DriverLockTest, AYieldLetsTheWaitingThreadInFirst) {
  std::mutex order_mutex;
  std::vector<int> order;
  const auto note = [&](int step) {
    const std::lock_guard<std::mutex> lock(order_mutex);
    order.push_back(step);
  };
  std::atomic<bool> waiting{false};
  std::thread other;
  {
    const auto held = rad::app::DriverLock::hold();
    note(1);
    rad::app::DriverLock::yield();  // no one waits: goes on at once
    other = std::thread([&] {
      waiting = true;
      const auto lock = rad::app::DriverLock::hold();
      note(2);
    });
    while (!waiting) std::this_thread::yield();
    std::this_thread::sleep_for(50ms);  // the other thread now waits in the lock
    rad::app::DriverLock::yield();      // it draws here
    note(3);
  }
  other.join();
  EXPECT_EQ(order, (std::vector<int>{1, 2, 3}));
}

TEST_F(DriverLockTest, ALetGoAndAskedForAgainQueuesBehindAWaitingThread) {
  // The worker lets go between its batches and asks again at once; a frame of the window's that
  // was waiting gets the lock first (a plain mutex lets the worker barge back in, and the frame
  // could wait for several batches). Each time round, then with three waiting threads.
  for (int waiting = 1; waiting <= 3; ++waiting) {
    std::mutex order_mutex;
    std::vector<int> order;
    const auto note = [&](int who) {
      const std::lock_guard<std::mutex> lock(order_mutex);
      order.push_back(who);
    };
    std::vector<std::thread> threads;
    {
      auto held = std::make_unique<rad::app::DriverLock::Held>(rad::app::DriverLock::hold());
      for (int k = 1; k <= waiting; ++k) {
        threads.emplace_back([&note, k] {
          const auto lock = rad::app::DriverLock::hold();
          note(k);
        });
        std::this_thread::sleep_for(30ms);  // it waits in the lock before the next one starts
      }
      held.reset();
      const auto again = rad::app::DriverLock::hold();
      note(0);
    }
    for (auto& thread : threads) thread.join();
    std::vector<int> expected;
    for (int k = 1; k <= waiting; ++k) expected.push_back(k);
    expected.push_back(0);
    EXPECT_EQ(order, expected) << waiting << " waiting";
  }
}

TEST_F(DriverLockTest, OffItHoldsNothing) {
  rad::app::DriverLock::configure_for("NVIDIA GeForce");
  const auto held = rad::app::DriverLock::hold();
  std::thread other([] { const auto lock = rad::app::DriverLock::hold(); });
  other.join();  // would never end if the lock were on
  rad::app::DriverLock::yield();
  SUCCEED();
}

}  // namespace
