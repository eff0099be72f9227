// Pipeline: results in push order on any number of threads, the earliest item's
// exception, and a producer that stops early.
#include "src/common/pipeline.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace proofline {
namespace {

TEST(Pipeline, ResultsComeInPushOrderOnAnyNumberOfThreads) {
  for (std::size_t threads : {1u, 2u, 4u}) {
    for (std::size_t batch : {1u, 3u, 64u}) {
      Pipeline<std::string, std::size_t> pipeline(
          threads, [](std::string& item) { return item.size(); }, batch);
      std::vector<std::size_t> expected;
      for (std::size_t i = 0; i < 1000; ++i) {
        pipeline.push(std::string(i % 37, 'x'));
        expected.push_back(i % 37);
      }
      EXPECT_EQ(pipeline.finish(), expected) << threads << " threads, batches of " << batch;
    }
  }
}

TEST(Pipeline, WorkOverlapsProductionOnAnotherThread) {
  // Every item is worked on while the producer waits for it: possible only when a
  // thread other than the producer's takes the batches.
  std::atomic<int> done{0};
  Pipeline<int, int> pipeline(
      2, [&](int& item) { return ++done, item * 2; }, 1);
  for (int i = 0; i < 5; ++i) {
    pipeline.push(i);
    for (int wait = 0; done.load() <= i && wait < 100000; ++wait) std::this_thread::yield();
    EXPECT_EQ(done.load(), i + 1);
  }
  EXPECT_EQ(pipeline.finish(), (std::vector<int>{0, 2, 4, 6, 8}));
}

TEST(Pipeline, TheEarliestItemsExceptionIsRethrownAfterAllWereWorkedOn) {
  std::atomic<int> calls{0};
  Pipeline<int, int> pipeline(
      2,
      [&](int& item) {
        ++calls;
        if (item % 10 == 7) throw std::runtime_error("item " + std::to_string(item));
        return item;
      },
      4);
  for (int i = 0; i < 100; ++i) pipeline.push(i);
  try {
    pipeline.finish();
    FAIL() << "expected the exception of item 7";
  } catch (const std::runtime_error& error) {
    EXPECT_STREQ(error.what(), "item 7");
  }
  EXPECT_EQ(calls.load(), 100);
}

TEST(Pipeline, AProducerThatStopsEarlyLeavesNoThreadRunning) {
  std::atomic<int> calls{0};
  {
    Pipeline<int, int> pipeline(
        3, [&](int& item) { return ++calls, item; }, 2);
    for (int i = 0; i < 50; ++i) pipeline.push(i);
    // No finish(): the destructor stops and joins the workers.
  }
  EXPECT_LE(calls.load(), 50);
}

}  // namespace
}  // namespace proofline
