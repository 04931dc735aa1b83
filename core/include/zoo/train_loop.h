#pragma once
// The training loop's parts (core/src/train/README.md): the state a
// checkpoint holds, the step the loop takes, and the hooks around it.
//
//   for each epoch:   hooks.before_epoch
//     for each batch: hooks.should_stop? -> hooks.on_interrupt, return
//                     hooks.before_step; step.forward_backward;
//                     hooks.after_backward; step.apply; hooks.after_step
//     hooks.after_steps; hooks.validate         (the validation pass)
//     the curve grows; hooks.after_epoch        (early stopping, checkpoints, the log)
//
// The built-in hooks, in the order they run: the learning-rate schedule,
// the data-parallel reduction (or the Ctrl-C check), validation, early
// stopping, checkpoints, logging and progress. Trainer::add_hook appends
// more after them.
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "zoo/model.h"
#include "zoo/optimizer.h"
#include "zoo/precision.h"

namespace zoo {

class BatchSource;
struct TrainOptions;
struct CurvePoint;
struct EpochLog;

// Running sums of the loss terms within an epoch.
struct LossSums {
  std::map<std::string, double> sum;
  int64_t batches = 0;
  void add(const std::map<std::string, double>& terms);
  std::map<std::string, double> mean() const;
};

// The loss terms as numbers; a non-finite one is an error naming the
// 1-based epoch (epoch + 1) and the batch.
std::map<std::string, double> loss_numbers(const LossTerms& terms, int64_t epoch, int64_t batch);
// Removes kLossWeightTerm (zoo/loss_weight.h) from `terms` and returns it;
// -1 where the model gives none. A negative weight is an error.
double take_loss_weight(std::map<std::string, double>& terms);

// What a checkpoint holds besides the model and optimizer: where training
// is, and what it has seen.
struct TrainState {
  int64_t epoch = 0;  // epochs completed
  int64_t batch = 0;  // batches of the current epoch completed
  double best = std::numeric_limits<double>::infinity();
  int64_t best_epoch = 0;  // 1-based epoch of `best`; the phase's start epoch after a reset
  bool stopped = false;    // early stopped: no epoch is left to run
  LossSums partial;
  double partial_seconds = 0.0;   // the training seconds of `partial` (an interrupted epoch)
  std::vector<CurvePoint> curve;  // every completed epoch
  std::string window;             // WindowSpec::describe() of the training batches
};

// One optimisation step as the trainer takes it (and `zoo bench` times it):
// the loss's forward in the configured precision and its backward, then,
// after the hooks have seen the gradients, clipping and the optimizer's step.
class TrainStep {
 public:
  TrainStep(Model& model, const TrainOptions& options);
  ~TrainStep();
  TrainStep(const TrainStep&) = delete;
  TrainStep& operator=(const TrainStep&) = delete;

  // Zeroes the gradients, computes the loss terms and back-propagates
  // "total"; returns the terms as numbers (loss_numbers).
  std::map<std::string, double> forward_backward(const Batch& batch, int64_t epoch,
                                                 int64_t batch_index);
  // Clips the gradient norm to grad_clip (0: off) and steps the optimizer.
  void apply();
  void set_lr(double lr);
  torch::optim::Optimizer& optimizer() { return *optimizer_; }
  // The trained parameters (those that require gradients).
  const std::vector<at::Tensor>& parameters() const { return parameters_; }

 private:
  Model& model_;
  std::shared_ptr<const Optimizer> factory_;  // keeps a plugin's optimizer loaded
  std::unique_ptr<torch::optim::Optimizer> optimizer_;
  std::vector<at::Tensor> parameters_;
  Precision precision_;
  double grad_clip_;
};

// What the hooks see and share during fit().
struct TrainContext {
  TrainContext(Model& m, TrainStep& s, BatchSource& t, BatchSource* v, const TrainOptions& o,
               TrainState& st)
      : model(m), step(s), train(t), val(v), options(o), state(st) {}
  Model& model;
  TrainStep& step;
  BatchSource& train;  // all of each batch (a data-parallel rank: not only its part)
  BatchSource* val;    // null: no validation split
  const TrainOptions& options;
  TrainState& state;
  bool leader = true;  // writes checkpoints (data-parallel: rank 0)

  int64_t epoch = 0;               // 0-based, the one running
  int64_t batch = 0;               // the step's batch index
  bool objective_changed = false;  // Model::begin_epoch said so for this epoch
  // The step's loss terms (after after_backward: the whole batch's) and,
  // when the model gives one, its kLossWeightTerm (removed from `terms`).
  std::map<std::string, double> terms;
  double loss_weight = -1.0;                // < 0: the model gives none
  int64_t step_windows = 0;                 // windows of the whole batch
  int64_t windows_done = 0;                 // this epoch
  double lr = 0.0;                          // of the epoch's first step
  std::map<std::string, double> val_terms;  // validate: the validation means
  double train_seconds = 0.0;               // this epoch's training steps
  double epoch_seconds = 0.0;               // and its validation
  bool improved = false;                    // after_epoch: this epoch's score is the best
  int64_t without = 0;                      // epochs since the best
};

class TrainHook {
 public:
  virtual ~TrainHook();
  virtual void before_epoch(TrainContext&) {}
  virtual void before_step(TrainContext&) {}
  virtual void after_backward(TrainContext&) {}
  virtual void after_step(TrainContext&) {}
  virtual void after_steps(TrainContext&) {}  // the epoch's training steps are done
  virtual void validate(TrainContext&) {}     // fills val_terms
  virtual void after_epoch(TrainContext&, EpochLog&) {}
  // The loop stops before the next batch when a hook says so.
  virtual bool should_stop(TrainContext&) { return false; }
  virtual void on_interrupt(TrainContext&) {}
};

}  // namespace zoo
