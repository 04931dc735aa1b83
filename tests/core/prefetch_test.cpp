// BatchPrefetcher: the source's batches in order, built on another thread,
// at most `depth` ahead; errors reach the caller; stopping never hangs.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

#include <zoo/error.h>
#include <zoo/prefetch.h>

namespace {

// Batch i of epoch e has batch_size() = 1 + i + 10 e; batch `fail_at` throws.
struct CountingSource : zoo::BatchSource {
  int64_t batches = 6, fail_at = -1;
  std::atomic<int64_t> built{0};
  std::thread::id thread;
  int64_t num_batches() const override { return batches; }
  int64_t num_windows() const override { return batches; }
  int64_t batch_windows(int64_t index) const override { return 1 + index; }  // in epoch 0
  zoo::Batch batch(int64_t index, int64_t epoch) override {
    thread = std::this_thread::get_id();
    if (index == fail_at) throw zoo::Error("batch " + std::to_string(index) + ": unreadable");
    ++built;
    return zoo::Batch::empty(1 + index + 10 * epoch, 2, 3);
  }
};

TEST(BatchPrefetcher, GivesTheBatchesInOrderFromAnotherThread) {
  CountingSource source;
  zoo::BatchPrefetcher batches(source, 2, 1);
  for (int64_t i = 2; i < 6; ++i)
    EXPECT_EQ(batches.next().batch_size(), 1 + i + 10);
  EXPECT_NE(source.thread, std::this_thread::get_id());
  EXPECT_THROW(batches.next(), zoo::Error);  // all taken
}

TEST(BatchPrefetcher, BuildsAtMostDepthAhead) {
  CountingSource source;
  source.batches = 20;
  zoo::BatchPrefetcher batches(source, 0, 0, 3);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(source.built.load(), 3);
  batches.next();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(source.built.load(), 4);
}  // destroyed with a full queue: returns

TEST(BatchPrefetcher, RethrowsAfterTheBatchesBeforeTheError) {
  CountingSource source;
  source.fail_at = 2;
  zoo::BatchPrefetcher batches(source, 0, 0);
  EXPECT_EQ(batches.next().batch_size(), 1);
  EXPECT_EQ(batches.next().batch_size(), 2);
  try {
    batches.next();
    FAIL() << "no error";
  } catch (const zoo::Error& e) {
    EXPECT_STREQ(e.what(), "batch 2: unreadable");
  }
}

TEST(BatchPrefetcher, NothingToDoFromTheLastBatchOn) {
  CountingSource source;
  zoo::BatchPrefetcher batches(source, 6, 0);
  EXPECT_THROW(batches.next(), zoo::Error);
  EXPECT_EQ(source.built.load(), 0);
}

}  // namespace
