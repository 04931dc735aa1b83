#pragma once
// Internal to libzoo_core: the trainer's data-parallel pieces (Trainer::
// set_process_group; zoo/distributed.h).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <torch/types.h>

#include "zoo/distributed.h"
#include "zoo/trainer.h"

namespace zoo::internal {

// A rank's view of a BatchSource: batch(b, e) is its part of batch b
// (shard_of). A part that would be empty (a last batch smaller than the
// number of ranks) is the batch's last window with weight 0, so that every
// rank runs the same collectives.
class RankBatches : public BatchSource {
 public:
  RankBatches(BatchSource& all, int rank, int world) : all_(all), rank_(rank), world_(world) {}
  int64_t num_batches() const override { return all_.num_batches(); }
  int64_t num_windows() const override { return all_.num_windows(); }
  int64_t batch_windows(int64_t index) const override;  // of the part built (>= 1)
  Batch batch(int64_t index, int64_t epoch) override;
  // The windows of batch `index` that this rank's step counts (0 for a stand-in).
  int64_t weight(int64_t index) const;

 private:
  BatchSource& all_;
  int rank_, world_;
};

struct StepSums {
  std::map<std::string, double> terms;  // of the whole batch
  bool stop = false;                    // some rank was asked to stop
};
// After the backward pass of one step: every gradient and loss term
// becomes sum_r w_r x rank r's / sum_r w_r, with w_r a rank's `weight` (its
// windows, or its loss's kLossWeightTerm), so that each rank holds the
// whole batch's mean; `stop` is or-ed.
StepSums all_reduce_step(ProcessGroup& group, const std::vector<torch::Tensor>& parameters,
                         double weight, const std::map<std::string, double>& terms, bool stop);

// Validation split by batches (batch b on rank b % world): every rank gets
// every batch's terms, in batch order, from the ones it computed (`mine`,
// by batch index). The sums of zeros that the gathering adds are exact, so
// the mean over batches is the one a single process computes.
std::vector<std::map<std::string, double>> gather_batches(
    ProcessGroup& group, int64_t num_batches,
    const std::map<int64_t, std::map<std::string, double>>& mine);

}  // namespace zoo::internal
