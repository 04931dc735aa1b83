// The built-in hooks of the training loop (zoo/train_hooks.h).
#include "zoo/train_hooks.h"

#include <fmt/format.h>
#include <torch/torch.h>

#include <cmath>
#include <ostream>

#include "../data_parallel.h"
#include "checkpoint.h"
#include "zoo/prefetch.h"
#include "zoo/runtime.h"
#include "zoo/text.h"
#include "zoo/trainer.h"

namespace zoo {

TrainHook::~TrainHook() = default;

// ---- learning rate -------------------------------------------------------

namespace {

// The scores the schedule follows: each completed epoch's validation total
// (training total without validation), of the model's last objective once
// it has begun.
std::vector<double> schedule_scores(const TrainContext& c) {
  const int64_t from =
      c.epoch >= c.model.final_objective_epoch() ? c.model.final_objective_epoch() : 0;
  std::vector<double> scores;
  for (const CurvePoint& p : c.state.curve)
    if (p.epoch > from) scores.push_back(std::isnan(p.val) ? p.train : p.val);
  return scores;
}

}  // namespace

void LrScheduleHook::before_epoch(TrainContext& c) {
  c.lr = c.options.lr *
         schedule_->factor(static_cast<double>(c.epoch), c.options.epochs, schedule_scores(c));
}

void LrScheduleHook::before_step(TrainContext& c) {
  const double progress = static_cast<double>(c.epoch) +
                          static_cast<double>(c.batch) / static_cast<double>(c.train.num_batches());
  c.step.set_lr(c.options.lr * schedule_->factor(progress, c.options.epochs, schedule_scores(c)));
}

// ---- stopping and data parallelism ----------------------------------------

bool InterruptHook::should_stop(TrainContext&) {
  return InterruptGuard::requested();
}

DataParallelHook::DataParallelHook(ProcessGroup& group, BatchSource& train)
    : group_(group),
      parts_(std::make_unique<internal::RankBatches>(train, group.rank(), group.size())) {}
DataParallelHook::~DataParallelHook() = default;

BatchSource& DataParallelHook::source() {
  return *parts_;
}

void DataParallelHook::before_epoch(TrainContext&) {
  seconds_ = 0.0, steps_ = 0;
}

void DataParallelHook::after_backward(TrainContext& c) {
  // This rank's part weighs its windows (a stand-in part 0) unless the
  // model gives the weight itself (zoo/loss_weight.h).
  const int64_t windows = parts_->weight(c.batch);
  const double weight =
      c.loss_weight < 0 ? static_cast<double>(windows) : (windows > 0 ? c.loss_weight : 0.0);
  const auto start = std::chrono::steady_clock::now();
  internal::StepSums sums = internal::all_reduce_step(group_, c.step.parameters(), weight, c.terms,
                                                      InterruptGuard::requested());
  seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ++steps_;
  c.terms = std::move(sums.terms);
  stop_all_ = sums.stop;
}

void DataParallelHook::after_epoch(TrainContext&, EpochLog& entry) {
  if (steps_ > 0) entry.all_reduce_ms = 1000.0 * seconds_ / static_cast<double>(steps_);
}

// ---- validation and early stopping ----------------------------------------

void ValidationHook::validate(TrainContext& c) {
  c.val_terms.clear();
  if (!c.val || c.val->num_batches() == 0) return;
  Model& model = c.model;
  model.module()->eval();
  torch::NoGradGuard no_grad;
  const torch::Device device = model.module()->parameters().front().device();
  const int64_t B = c.val->num_batches();
  // Batch b is computed on rank b % size (on every rank when there are
  // fewer batches than ranks) and gathered.
  const bool split = group_ && B >= group_->size();
  std::map<int64_t, std::map<std::string, double>> mine;  // by batch
  BatchPrefetcher batches(*c.val, 0, 0);
  for (int64_t b = 0; b < B; ++b) {
    Batch batch = batches.next();  // val.batch(b, 0); built on every rank (cheap), kept on one
    if (split && b % group_->size() != group_->rank()) continue;
    if (device != torch::kCPU) batch = batch.to(device);
    mine[b] = loss_numbers(model.loss(batch), c.epoch, b);
    take_loss_weight(mine[b]);  // whole batches here: not needed
    crash_point("validation-batch");
  }
  LossSums sums;
  if (split) {
    for (const auto& terms : internal::gather_batches(*group_, B, mine))
      sums.add(terms);
  } else {
    for (const auto& [b, terms] : mine)
      sums.add(terms);
  }
  c.val_terms = sums.mean();
}

void EarlyStoppingHook::before_epoch(TrainContext& c) {
  // A changed objective (e.g. the end of an MSE pre-training) makes the
  // earlier epochs' validation loss incomparable: best.pt (and the
  // patience count) start afresh.
  if (c.objective_changed) {
    c.state.best = std::numeric_limits<double>::infinity();
    c.state.best_epoch = c.epoch;
  }
}

void EarlyStoppingHook::after_epoch(TrainContext& c, EpochLog& entry) {
  const double score = entry.val.empty() ? entry.train["total"] : entry.val["total"];
  c.improved = score < c.state.best - c.options.min_delta;
  if (c.improved) c.state.best = score, c.state.best_epoch = entry.epoch;
  // Patience counts the epochs of the model's last objective only.
  c.without = entry.epoch - c.state.best_epoch;
  c.state.stopped = c.options.patience > 0 && c.epoch >= c.model.final_objective_epoch() &&
                    c.without >= c.options.patience && c.state.epoch < c.options.epochs;
}

// ---- checkpoints and the log ----------------------------------------------

void CheckpointHook::after_epoch(TrainContext& c, EpochLog&) {
  if (!c.leader) return;
  if (c.improved) save_checkpoint(dir_ / "best.pt", c.model, c.step.optimizer(), c.state, hash_);
  save_checkpoint(dir_ / "last.pt", c.model, c.step.optimizer(), c.state, hash_);
}

void CheckpointHook::on_interrupt(TrainContext& c) {
  if (c.leader) save_checkpoint(dir_ / "last.pt", c.model, c.step.optimizer(), c.state, hash_);
}

namespace {
std::string terms_string(const std::map<std::string, double>& terms) {
  std::vector<std::string> parts;
  for (const auto& [k, v] : terms)
    parts.push_back(fmt::format("{}={:.6g}", k, v));
  return join(parts, " ");
}
}  // namespace

void LoggerHook::before_epoch(TrainContext& c) {
  bar_.emplace(progress_, fmt::format("epoch {}/{}", c.epoch + 1, c.options.epochs),
               c.train.num_windows(), "windows");
}

void LoggerHook::after_step(TrainContext& c) {
  bar_->update(c.windows_done, fmt::format("loss {:.4f}", c.state.partial.mean()["total"]));
}

void LoggerHook::after_steps(TrainContext& c) {
  bar_->finish(fmt::format("loss {:.4f}", c.state.partial.mean()["total"]));
}

void LoggerHook::on_interrupt(TrainContext& c) {
  bar_->finish(c.leader ? "interrupted: saved " + last_.string() : "interrupted");
}

void LoggerHook::after_epoch(TrainContext& c, EpochLog& entry) {
  if (!log_) return;
  *log_ << fmt::format(
      "epoch {} lr={:.3g} train {} | val {} | {:.1f}s {:.0f} windows/s{}{}\n", entry.epoch,
      entry.lr, terms_string(entry.train), entry.val.empty() ? "-" : terms_string(entry.val),
      entry.seconds, entry.windows_per_second,
      data_parallel_ ? fmt::format(" | all-reduce {:.2f} ms a step", entry.all_reduce_ms) : "",
      c.improved ? " | best" : "");
  if (c.state.stopped)
    *log_ << fmt::format(
        "# early stop after epoch {}: {} epochs without an improvement of more than {:g}; "
        "best epoch {} ({:.6g})\n",
        entry.epoch, c.without, c.options.min_delta, c.state.best_epoch, c.state.best);
  *log_ << std::flush;
}

}  // namespace zoo
