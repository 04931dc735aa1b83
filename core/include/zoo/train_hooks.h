#pragma once
// The built-in hooks of the training loop (zoo/train_loop.h), one job
// each, in the order Trainer::fit runs them.
#include <chrono>
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>

#include "zoo/progress.h"
#include "zoo/train_loop.h"

namespace zoo {

class ProcessGroup;
namespace internal {
class RankBatches;
}

// Sets the rate of every step: [train] lr times the schedule's factor.
class LrScheduleHook : public TrainHook {
 public:
  explicit LrScheduleHook(std::shared_ptr<const LrSchedule> schedule)
      : schedule_(std::move(schedule)) {}
  void before_epoch(TrainContext& c) override;  // c.lr: the rate at the epoch's start
  void before_step(TrainContext& c) override;

 private:
  std::shared_ptr<const LrSchedule> schedule_;
};

// One process: stop at the next batch after a Ctrl-C (InterruptGuard).
class InterruptHook : public TrainHook {
 public:
  bool should_stop(TrainContext&) override;
};

// Data-parallel training: each rank trains on its part of every batch
// (source()), and after the backward pass the gradients and loss terms are
// summed over the ranks, weighted by the parts' windows; a Ctrl-C on any
// rank stops all of them at the same batch.
class DataParallelHook : public TrainHook {
 public:
  DataParallelHook(ProcessGroup& group, BatchSource& train);
  ~DataParallelHook() override;
  BatchSource& source();  // this rank's part of each batch
  void before_epoch(TrainContext& c) override;
  void after_backward(TrainContext& c) override;
  void after_epoch(TrainContext& c, EpochLog& entry) override;  // all_reduce_ms
  bool should_stop(TrainContext&) override { return stop_all_; }

 private:
  ProcessGroup& group_;
  std::unique_ptr<internal::RankBatches> parts_;
  bool stop_all_ = false;
  double seconds_ = 0.0;  // in all-reduce this epoch
  int64_t steps_ = 0;
};

// The validation pass after each epoch's training (no gradients): the mean
// loss terms over the validation split; with a process group each rank
// computes its share of the batches and they are gathered.
class ValidationHook : public TrainHook {
 public:
  explicit ValidationHook(ProcessGroup* group) : group_(group) {}
  void validate(TrainContext& c) override;

 private:
  ProcessGroup* group_;
};

// The best epoch and early stopping on the validation total (the training
// total without validation): an epoch improves when it is below the best by
// more than min_delta; training stops after `patience` epochs of the
// model's last objective without one. A changed objective
// (Model::begin_epoch) starts the choice of the best afresh.
class EarlyStoppingHook : public TrainHook {
 public:
  void before_epoch(TrainContext& c) override;
  void after_epoch(TrainContext& c, EpochLog& entry) override;
};

// best.pt when the epoch improved, last.pt after every epoch and at an
// interrupt; the leader only.
class CheckpointHook : public TrainHook {
 public:
  CheckpointHook(std::filesystem::path dir, std::string config_hash)
      : dir_(std::move(dir)), hash_(std::move(config_hash)) {}
  void after_epoch(TrainContext& c, EpochLog& entry) override;
  void on_interrupt(TrainContext& c) override;

 private:
  std::filesystem::path dir_;
  std::string hash_;
};

// The progress bar of each epoch (`progress`) and one line per epoch in
// `log` (either may be null).
class LoggerHook : public TrainHook {
 public:
  LoggerHook(std::ostream* progress, std::ostream* log, std::filesystem::path last,
             bool data_parallel)
      : progress_(progress), log_(log), last_(std::move(last)), data_parallel_(data_parallel) {}
  void before_epoch(TrainContext& c) override;
  void after_step(TrainContext& c) override;
  void after_steps(TrainContext& c) override;
  void after_epoch(TrainContext& c, EpochLog& entry) override;
  void on_interrupt(TrainContext& c) override;

 private:
  std::ostream* progress_;
  std::ostream* log_;
  std::filesystem::path last_;
  bool data_parallel_;
  std::optional<Progress> bar_;
};

}  // namespace zoo
