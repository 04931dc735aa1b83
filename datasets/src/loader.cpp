#include "zoo/datasets/loader.h"

#include <algorithm>
#include <numeric>
#include <random>

#include <fmt/format.h>
#include <zoo/error.h>

#include "zoo/datasets/collate.h"

namespace zoo::data {

std::vector<std::size_t> split_indices(const WindowSet& set, Split split, int64_t max_windows,
                                       uint64_t seed) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < set.windows.size(); ++i) {
    if (set.windows[i].split == split) out.push_back(i);
  }
  if (max_windows > 0 && static_cast<int64_t>(out.size()) > max_windows) {
    std::mt19937_64 rng(seed * 0x9e3779b97f4a7c15ull + static_cast<uint64_t>(split) + 1);
    std::shuffle(out.begin(), out.end(), rng);
    out.resize(static_cast<std::size_t>(max_windows));
    std::sort(out.begin(), out.end());
  }
  return out;
}

WindowLoader::WindowLoader(const WindowSet& set, std::vector<std::size_t> indices,
                           WindowOptions windows, LoaderOptions options)
    : set_(set), indices_(std::move(indices)), windows_(windows), options_(options) {
  if (options_.batch_size < 1) throw Error("loader: batch_size must be >= 1");
}

int64_t WindowLoader::num_batches() const {
  return (num_windows() + options_.batch_size - 1) / options_.batch_size;
}

void WindowLoader::order_for(int64_t epoch) {
  // order_epoch_ starts at -1 with no order built: epoch -1 must build it too.
  if (order_epoch_ == epoch && order_.size() == indices_.size()) return;
  order_ = indices_;
  if (options_.shuffle) {
    std::mt19937_64 rng(options_.seed * 0x9e3779b97f4a7c15ull + static_cast<uint64_t>(epoch));
    std::shuffle(order_.begin(), order_.end(), rng);
  }
  order_epoch_ = epoch;
}

int64_t WindowLoader::batch_windows(int64_t index) const {
  if (index < 0 || index >= num_batches()) throw Error("loader: batch index out of range");
  return std::min(options_.batch_size, num_windows() - index * options_.batch_size);
}

Batch WindowLoader::batch(int64_t index, int64_t epoch) {
  return batch_part(index, epoch, 0, batch_windows(index));
}

Batch WindowLoader::batch_part(int64_t index, int64_t epoch, int64_t begin, int64_t end) {
  const int64_t windows = batch_windows(index);
  if (begin < 0 || begin >= end || end > windows)
    throw Error(fmt::format("loader: part [{}, {}) of a batch of {} windows", begin, end, windows));
  order_for(epoch);
  const auto first = order_.begin() + static_cast<std::ptrdiff_t>(index * options_.batch_size);
  std::vector<std::size_t> chosen(first + begin, first + end);
  return collate(set_.recordings, set_.windows, chosen, windows_);
}

}  // namespace zoo::data
