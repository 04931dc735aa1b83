#include "zoo/prefetch.h"

#include <algorithm>

#include "zoo/error.h"

namespace zoo {

BatchPrefetcher::BatchPrefetcher(BatchSource& source, int64_t first, int64_t epoch, int64_t depth)
    : source_(source), depth_(std::max<int64_t>(1, depth)) {
  remaining_ = std::max<int64_t>(0, source.num_batches() - first);
  thread_ = std::thread([this, first, epoch] { produce(first, epoch); });
}

BatchPrefetcher::~BatchPrefetcher() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void BatchPrefetcher::produce(int64_t first, int64_t epoch) {
  for (int64_t b = first; b < source_.num_batches(); ++b) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [&] { return stop_ || static_cast<int64_t>(ready_.size()) < depth_; });
      if (stop_) return;
    }
    try {
      Batch batch = source_.batch(b, epoch);
      std::lock_guard<std::mutex> lock(mutex_);
      ready_.push_back(std::move(batch));
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      error_ = std::current_exception();
      changed_.notify_all();
      return;
    }
    changed_.notify_all();
  }
}

Batch BatchPrefetcher::next() {
  std::unique_lock<std::mutex> lock(mutex_);
  if (remaining_ == 0) throw Error("BatchPrefetcher: every batch has been taken");
  changed_.wait(lock, [&] { return !ready_.empty() || error_; });
  if (ready_.empty()) std::rethrow_exception(error_);
  Batch batch = std::move(ready_.front());
  ready_.pop_front();
  --remaining_;
  lock.unlock();
  changed_.notify_all();
  return batch;
}

}  // namespace zoo
