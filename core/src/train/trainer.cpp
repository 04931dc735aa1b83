// Trainer::fit: the epoch loop. Everything around a step is a hook
// (zoo/train_hooks.h); checkpoint files are checkpoint.cpp's.
#include "zoo/trainer.h"

#include <fmt/format.h>
#include <torch/torch.h>

#include <chrono>
#include <cmath>

#include "checkpoint.h"
#include "zoo/distributed.h"
#include "zoo/error.h"
#include "zoo/prefetch.h"
#include "zoo/runtime.h"
#include "zoo/select.h"
#include "zoo/train_hooks.h"

namespace zoo {
namespace fs = std::filesystem;

BatchSource::~BatchSource() = default;

Batch BatchSource::batch_part(int64_t index, int64_t epoch, int64_t begin, int64_t end) {
  Batch whole = batch(index, epoch);
  return select_windows(whole, torch::arange(begin, end, torch::kLong));
}

namespace {

// The window shape of a batch.
WindowSpec window_of(const Batch& batch) {
  WindowSpec w;
  w.history = batch.history_frames(), w.future = batch.future_frames();
  w.frame_rate = 1.0 / batch.dt;
  return w;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The hooks in the order they run; calls `f` on each.
struct Hooks {
  std::vector<std::shared_ptr<TrainHook>> list;
  template <class F>
  void each(F&& f) {
    for (auto& h : list)
      f(*h);
  }
  bool should_stop(TrainContext& c) {
    bool stop = false;
    for (auto& h : list)
      stop = h->should_stop(c) || stop;
    return stop;
  }
};

}  // namespace

Trainer::Trainer(TrainOptions options, fs::path dir, std::string config_hash,
                 std::ostream* progress, std::ostream* log)
    : options_(options),
      dir_(std::move(dir)),
      config_hash_(std::move(config_hash)),
      progress_(progress),
      log_(log) {}

TrainResult Trainer::fit(Model& model, BatchSource& train, BatchSource* val, bool resume) {
  TrainStep step(model, options_);  // refuses a model without parameters
  if (train.num_batches() == 0) throw Error("training split is empty: no windows to train on");
  TrainState state;
  if (resume) state = resume_from(dir_ / "last.pt", model, step.optimizer(), config_hash_);
  auto module = model.module();
  const torch::Device device = module->parameters().front().device();

  Hooks hooks;
  hooks.list.push_back(std::make_shared<LrScheduleHook>(options_.schedule_or_default()));
  std::shared_ptr<DataParallelHook> parallel;
  if (group_) {
    parallel = std::make_shared<DataParallelHook>(*group_, train);
    hooks.list.push_back(parallel);
  } else {
    hooks.list.push_back(std::make_shared<InterruptHook>());
  }
  hooks.list.push_back(std::make_shared<ValidationHook>(group_));
  hooks.list.push_back(std::make_shared<EarlyStoppingHook>());
  hooks.list.push_back(std::make_shared<CheckpointHook>(dir_, config_hash_));
  hooks.list.push_back(
      std::make_shared<LoggerHook>(progress_, log_, dir_ / "last.pt", group_ != nullptr));
  for (const auto& h : extra_hooks_)
    hooks.list.push_back(h);
  BatchSource& source = parallel ? parallel->source() : train;

  TrainContext c{model, step, train, val, options_, state};
  c.leader = !group_ || group_->rank() == 0;
  TrainResult result;
  InterruptGuard guard;
  auto finish = [&] {
    result.completed_epochs = state.epoch;
    result.best_val = state.best;
    result.best_epoch = state.best_epoch;
    result.stopped_early = state.stopped;
    return result;
  };
  for (int64_t epoch = state.epoch; epoch < options_.epochs && !state.stopped; ++epoch) {
    c.epoch = epoch;
    c.objective_changed = model.begin_epoch(epoch);
    hooks.each([&](TrainHook& h) { h.before_epoch(c); });
    module->train();
    c.windows_done = 0;
    // An epoch resumed after an interrupt counts the seconds before it too.
    const double carried = state.partial_seconds;
    const auto start = std::chrono::steady_clock::now();
    BatchPrefetcher batches(source, state.batch, epoch);  // built while the model runs
    for (int64_t b = state.batch; b < train.num_batches(); ++b) {
      c.batch = b;
      if (hooks.should_stop(c)) {
        state.epoch = epoch, state.batch = b;
        state.partial_seconds = carried + seconds_since(start);
        hooks.each([&](TrainHook& h) { h.on_interrupt(c); });
        result.interrupted = true;
        return finish();
      }
      Batch batch = batches.next();  // source.batch(b, epoch)
      if (state.window.empty())
        state.window = has_window_ ? window_.describe() : window_of(batch).describe();
      if (device != torch::kCPU) batch = batch.to(device);
      c.step_windows = group_ ? train.batch_windows(b) : batch.batch_size();
      hooks.each([&](TrainHook& h) { h.before_step(c); });
      c.terms = step.forward_backward(batch, epoch, b);
      c.loss_weight = take_loss_weight(c.terms);
      hooks.each([&](TrainHook& h) { h.after_backward(c); });  // data parallel: the whole batch's
      step.apply();
      crash_point("train-batch");
      state.partial.add(c.terms);
      c.windows_done += c.step_windows;
      hooks.each([&](TrainHook& h) { h.after_step(c); });
    }
    c.train_seconds = carried + seconds_since(start);
    hooks.each([&](TrainHook& h) { h.after_steps(c); });
    const auto validation_start = std::chrono::steady_clock::now();
    hooks.each([&](TrainHook& h) { h.validate(c); });
    c.epoch_seconds = c.train_seconds + seconds_since(validation_start);

    EpochLog entry;
    entry.epoch = epoch + 1;
    entry.train = state.partial.mean();
    entry.val = c.val_terms;
    entry.lr = c.lr;
    entry.seconds = c.train_seconds;
    entry.windows_per_second =
        static_cast<double>(train.num_windows()) / std::max(1e-9, entry.seconds);
    state.epoch = epoch + 1, state.batch = 0, state.partial = LossSums{}, state.partial_seconds = 0;
    state.curve.push_back({entry.epoch, entry.train["total"],
                           entry.val.empty() ? std::nan("") : entry.val["total"], entry.lr,
                           c.epoch_seconds});
    hooks.each([&](TrainHook& h) { h.after_epoch(c, entry); });
    result.epochs.push_back(entry);
  }
  return finish();
}

}  // namespace zoo
