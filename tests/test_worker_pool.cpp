// The bnb planner's thread pool: every part runs once per index, the barrier holds every thread
// and runs its completion once, the thread count may change between runs, and runs after the
// threads fell asleep (longer gaps than their spin) and with more threads than cores work alike.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include "eisp/planning/planners/worker_pool.h"

namespace eisp {
namespace {

// Runs `runs` parts of `threads` threads on `pool`, checking that each index runs once per part
// and index 0 on the calling thread.
void expect_each_index_once(WorkerPool& pool, int threads, int runs, std::chrono::microseconds gap = {}) {
  const auto caller = std::this_thread::get_id();
  for (int r = 0; r < runs; ++r) {
    std::vector<std::atomic<int>> ran(static_cast<std::size_t>(threads));
    std::atomic<bool> zero_on_caller = false;
    pool.run(threads, [&](int i) {
      ran[static_cast<std::size_t>(i)].fetch_add(1);
      if (i == 0) zero_on_caller = std::this_thread::get_id() == caller;
    });
    for (int i = 0; i < threads; ++i)
      ASSERT_EQ(ran[static_cast<std::size_t>(i)].load(), 1) << "run " << r << " index " << i;
    ASSERT_TRUE(zero_on_caller) << "run " << r;
    if (gap.count() > 0) std::this_thread::sleep_for(gap);
  }
}

TEST(WorkerPool, RunsEveryIndexOnceAndTheFirstOnTheCallingThread) {
  WorkerPool pool;
  for (int threads : {1, 2, 3, 8}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    expect_each_index_once(pool, threads, 300);
  }
}

TEST(WorkerPool, TheThreadCountMayChangeAndThreadsMaySleepBetweenRuns) {
  WorkerPool pool;
  for (int threads : {2, 4, 1, 3, 2}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    expect_each_index_once(pool, threads, 5, std::chrono::milliseconds(2));  // past the spin: asleep
    expect_each_index_once(pool, threads, 50);
  }
}

TEST(WorkerPool, TheBarrierHoldsEveryThreadAndRunsItsCompletionOnce) {
  // Each round every thread adds to that round's sum; the completion checks the sum (all have
  // arrived, none has gone on) and moves to the next round. 4 and 8 threads: more than the cores.
  for (int threads : {1, 2, 4, 8}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    WorkerPool pool;
    constexpr int kRounds = 400;
    std::vector<std::atomic<int>> sum(kRounds);
    int round = 0, completions = 0;
    bool all_arrived = true;
    pool.run(threads, [&](int i) {
      while (round < kRounds) {
        sum[static_cast<std::size_t>(round)].fetch_add(i + 1);
        pool.arrive_and_wait([&] {
          all_arrived = all_arrived && sum[static_cast<std::size_t>(round)].load() == threads * (threads + 1) / 2;
          ++completions;
          ++round;
        });
      }
    });
    EXPECT_TRUE(all_arrived);
    EXPECT_EQ(completions, kRounds);
    for (int r = 0; r < kRounds; ++r) EXPECT_EQ(sum[static_cast<std::size_t>(r)].load(), threads * (threads + 1) / 2);
  }
}

TEST(WorkerPool, AnExceptionOfTheCallingThreadsPartLeavesTheRunOnceTheOthersAreDone) {
  WorkerPool pool;
  std::atomic<bool> other_done = false;
  EXPECT_THROW(pool.run(2,
                        [&](int i) {
                          if (i == 0) throw std::runtime_error("part 0");
                          std::this_thread::sleep_for(std::chrono::milliseconds(20));
                          other_done = true;
                        }),
               std::runtime_error);
  EXPECT_TRUE(other_done);
  expect_each_index_once(pool, 2, 10);  // and the pool still works
}

}  // namespace
}  // namespace eisp
