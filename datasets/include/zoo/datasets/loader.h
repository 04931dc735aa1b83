#pragma once
// WindowLoader: batches over one split of a dataset's windows, shuffled per
// epoch with a seed, optionally capped to max_windows (a seeded subset).
#include <cstdint>
#include <vector>

#include <zoo/trainer.h>

#include "zoo/datasets/window_cache.h"

namespace zoo::data {

struct LoaderOptions {
  int64_t batch_size = 64;
  bool shuffle = true;
  uint64_t seed = 0;
  int64_t max_windows = 0;  // 0 = all windows of the split
};

// Indices of the windows of `split`, capped to max_windows by a seeded
// draw (then in their original order, for locality).
std::vector<std::size_t> split_indices(const WindowSet& set, Split split, int64_t max_windows,
                                       uint64_t seed);

class WindowLoader : public BatchSource {
 public:
  WindowLoader(const WindowSet& set, std::vector<std::size_t> indices, WindowOptions windows,
               LoaderOptions options);
  int64_t num_batches() const override;
  int64_t num_windows() const override { return static_cast<int64_t>(indices_.size()); }
  // Validated; the last batch may be smaller.
  Batch batch(int64_t index, int64_t epoch) override;
  int64_t batch_windows(int64_t index) const override;
  // Collates the part's windows only.
  Batch batch_part(int64_t index, int64_t epoch, int64_t begin, int64_t end) override;

 private:
  const WindowSet& set_;
  std::vector<std::size_t> indices_;
  WindowOptions windows_;
  LoaderOptions options_;
  int64_t order_epoch_ = -1;
  std::vector<std::size_t> order_;
  void order_for(int64_t epoch);
};

}  // namespace zoo::data
