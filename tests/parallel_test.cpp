// The core's parallel loops: every index runs once, on a worker numbered below workerCount, whether the
// loop runs on the waiting pool, inside another loop (the pool busy: threads of its own) or from two threads
// at once; and a loop's results, written to their own slots, are the same on one thread and on many.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>
#include <vector>

#include "core/parallel.h"

namespace {

TEST(Parallel, EveryIndexOnceOnAWorkerOfItsOwnRange) {
  for (int round = 0; round < 300; ++round) {
    const int count = 1 + round % 41;
    const int threads = 1 + round % 4;
    std::vector<std::atomic<int>> runs(count);
    std::atomic<int> badWorker{0};
    const int workers = sky::workerCount(count, threads);
    sky::parallelForWorkers(count, threads, [&](int i, int worker) {
      if (worker < 0 || worker >= workers) ++badWorker;
      volatile double x = 0;
      for (int k = 0; k < 500 * (i % 5); ++k) x = x + std::sqrt(static_cast<double>(k));
      ++runs[i];
    });
    for (int i = 0; i < count; ++i) ASSERT_EQ(runs[i].load(), 1) << "index " << i << " of " << count;
    ASSERT_EQ(badWorker.load(), 0);
  }
}

TEST(Parallel, LoopsInsideLoopsAndFromTwoThreadsAtOnce) {
  std::atomic<long> total{0};
  std::atomic<int> wrong{0};
  auto caller = [&] {
    for (int round = 0; round < 100; ++round)
      sky::parallelFor(12, 4, [&](int) {
        std::vector<int> inner(7, 0);
        sky::parallelFor(7, 2, [&](int j) { ++inner[j]; });
        for (int v : inner)
          if (v != 1) ++wrong;
        ++total;
      });
  };
  std::thread first(caller), second(caller);
  first.join();
  second.join();
  EXPECT_EQ(total.load(), 2L * 100 * 12);
  EXPECT_EQ(wrong.load(), 0);
}

TEST(Parallel, SlotsAreTheSameOnOneThreadAndOnMany) {
  auto fill = [](int threads) {
    std::vector<double> slots(1000);
    sky::parallelFor(1000, threads, [&](int i) { slots[i] = std::sin(i) * std::sqrt(i + 1.0); });
    return slots;
  };
  const std::vector<double> one = fill(1);
  EXPECT_EQ(fill(2), one);
  EXPECT_EQ(fill(8), one);
}

}  // namespace
