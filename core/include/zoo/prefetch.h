#pragma once
// Batches built ahead of their use: one background thread runs a
// BatchSource (reading, windowing, collating) while the caller's thread runs
// the model, so the two overlap. Used by the trainer and by evaluation.
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>

#include <zoo/batch.h>
#include <zoo/trainer.h>

namespace zoo {

class BatchPrefetcher {
 public:
  // The batches first .. source.num_batches() - 1 of `epoch`, in order, at
  // most `depth` built and not yet taken (a bounded queue). `source` must
  // outlive the prefetcher and is called from its thread only.
  BatchPrefetcher(BatchSource& source, int64_t first, int64_t epoch, int64_t depth = 2);
  // Stops the thread after the batch it is building (never hangs on a full
  // queue) and joins it.
  ~BatchPrefetcher();
  BatchPrefetcher(const BatchPrefetcher&) = delete;
  BatchPrefetcher& operator=(const BatchPrefetcher&) = delete;

  // The next batch; rethrows what building it threw. Throws zoo::Error when
  // every batch has been taken.
  Batch next();

 private:
  void produce(int64_t first, int64_t epoch);

  BatchSource& source_;
  const int64_t depth_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Batch> ready_;
  std::exception_ptr error_;
  int64_t remaining_ = 0;  // batches not yet taken
  bool stop_ = false;
  std::thread thread_;  // last: started once the rest is set up
};

}  // namespace zoo
