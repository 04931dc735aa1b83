#pragma once
// Trainer: the epoch loop (zoo/train_loop.h) with its hooks: the optimizer
// and learning-rate schedule of [train.optimizer] / [train.schedule]
// (zoo/optimizer.h; Adam with step decay by default), gradient clipping, a
// validation pass per epoch and early stopping, best/last checkpoints
// written atomically, resume, and Ctrl-C that saves a checkpoint and stops
// cleanly (DESIGN §8, core/src/train/README.md).
//
// Determinism: the trainer draws nothing itself; the BatchSource shuffles
// with (seed, epoch), and the caller seeds torch before building the model.
// With one thread, the same config and seed give bit-identical losses, also
// across an interrupt and --resume.
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "zoo/batch.h"
#include "zoo/config.h"
#include "zoo/model.h"
#include "zoo/optimizer.h"
#include "zoo/precision.h"
#include "zoo/train_loop.h"
#include "zoo/window_spec.h"

namespace zoo {

class ProcessGroup;  // zoo/distributed.h
struct Registries;   // zoo/registry.h

// Where training batches come from (datasets/ implements it over windows).
class BatchSource {
 public:
  virtual ~BatchSource();
  virtual int64_t num_batches() const = 0;
  virtual int64_t num_windows() const = 0;
  // The index-th batch of `epoch` (the order may change with the epoch).
  virtual Batch batch(int64_t index, int64_t epoch) = 0;
  // How many windows the index-th batch holds (the same in every epoch).
  virtual int64_t batch_windows(int64_t index) const = 0;
  // Its windows [begin, end) only, 0 <= begin < end <= batch_windows(index):
  // a data-parallel rank's part (zoo/distributed.h). By default the whole
  // batch is built and the part taken; sources that can build only the
  // part (datasets' WindowLoader) do.
  virtual Batch batch_part(int64_t index, int64_t epoch, int64_t begin, int64_t end);
};

struct TrainOptions {
  int64_t epochs = 10;
  double lr = 1e-3;
  double lr_decay = 0.6;    // step decay factor (paper: 0.6) ...
  int64_t lr_step = 1;      // ... applied every lr_step epochs
  double grad_clip = 10.0;  // max gradient norm; 0 = off
  double weight_decay = 0.0;
  // [train.optimizer] and [train.schedule]; null: Adam with weight_decay,
  // and the step schedule of lr_decay and lr_step.
  std::shared_ptr<const Optimizer> optimizer;
  std::shared_ptr<const LrSchedule> schedule;
  // Early stopping on the validation total (the training total without a
  // validation split): an epoch improves when its score is below the best
  // so far by more than min_delta; training stops after `patience` epochs
  // without an improvement (0 = off: all `epochs` run). `epochs` is then
  // the maximum. best.pt is the best epoch's model.
  int64_t patience = 0;
  double min_delta = 0.0;
  // Of the matrix products in the loss's forward pass (the backward pass
  // follows it): "bf16" about halves a RHINO step on CPUs with AVX-512 BF16
  // (docs/results/README.md, "Precision"); fp32 by default.
  Precision precision = Precision::kFloat32;
  // A label, not a setting of the loop: this training is too short for its
  // scores to be results (a quick profile that does not beat constant
  // velocity). Reports list such runs as smoke tests in their header.
  bool smoke_test = false;

  // Reads the [train] table: epochs, lr, lr_decay, lr_step, grad_clip,
  // weight_decay, patience, min_delta, precision, and the optimizer and
  // schedule tables, built from `registries` (null: the built-in ones);
  // each bad value is a one-line error.
  static TrainOptions from_config(const Config& train, Registries* registries = nullptr);
  // The [train] table's keys (zoo config schema train); the loader's
  // batch_size, max_windows and val_max_windows among them.
  static Schema schema();

  // The optimizer and schedule to use: the tables', or the defaults.
  std::shared_ptr<const Optimizer> optimizer_or_default() const;
  std::shared_ptr<const LrSchedule> schedule_or_default() const;
};

struct EpochLog {
  int64_t epoch = 0;                    // 1-based
  std::map<std::string, double> train;  // mean of each loss term
  std::map<std::string, double> val;    // empty without validation
  double lr = 0.0;
  double seconds = 0.0;
  double windows_per_second = 0.0;
  // Data-parallel only: the mean wall time of a step's all-reduce (the
  // wait for the slowest rank included), milliseconds.
  double all_reduce_ms = 0.0;
};

// One point of a learning curve: the total loss of an epoch.
struct CurvePoint {
  int64_t epoch = 0;  // 1-based
  double train = 0.0;
  double val = 0.0;  // NaN without validation
  double lr = 0.0;
  double seconds = 0.0;  // the epoch's training and validation; NaN in checkpoints before it
};

struct TrainResult {
  std::vector<EpochLog> epochs;  // the epochs run by this call
  int64_t completed_epochs = 0;  // in total, including resumed ones
  double best_val = 0.0;         // lowest validation (or training) total
  int64_t best_epoch = 0;        // 1-based epoch of best.pt
  bool stopped_early = false;    // patience ran out before the maximum epochs
  bool interrupted = false;      // stopped by Ctrl-C after saving last.pt
};

class Trainer {
 public:
  // `dir` receives last.pt and best.pt; `config_hash` is stored in them and
  // must match on resume. Progress goes to `progress` (a bar on a terminal,
  // periodic lines otherwise; nullptr for none), one line per epoch to `log`.
  Trainer(TrainOptions options, std::filesystem::path dir, std::string config_hash,
          std::ostream* progress, std::ostream* log);

  // Data-parallel training (null: one process): each rank trains on its
  // part of every batch (shard_of), gradients are summed over the ranks
  // weighted by the parts' windows, so that every rank takes the step one
  // process takes on the whole batch; validation is split by batches and
  // gathered; rank 0 alone writes checkpoints; a Ctrl-C on any rank stops
  // all of them at the same batch. The group must outlive fit().
  void set_process_group(ProcessGroup* group) { group_ = group; }
  // The dataset's window shape, recorded in the checkpoints (its layout and
  // frame included) so that load_model refuses a dataset of another; without
  // it the shape is read from the first training batch (T, F, rate).
  void set_window(const WindowSpec& window) {
    window_ = window;
    has_window_ = true;
  }
  // A hook of the caller's, run after the built-in ones (zoo/train_loop.h).
  void add_hook(std::shared_ptr<TrainHook> hook) { extra_hooks_.push_back(std::move(hook)); }

  // Trains `model` (its module() must have parameters). With resume, loads
  // dir/last.pt first (model, optimizer, epoch, position in the epoch).
  TrainResult fit(Model& model, BatchSource& train, BatchSource* val, bool resume);

  struct CheckpointInfo {
    int64_t epochs = 0;            // epochs completed
    int64_t batch = 0;             // batches of the next epoch already done (interrupted)
    double partial_seconds = 0.0;  // and their training seconds
    std::string config_hash;
    int64_t best_epoch = 0;         // 0: not recorded (a checkpoint from before early stopping)
    bool stopped_early = false;     // training is over before the maximum epochs
    std::vector<CurvePoint> curve;  // every completed epoch (empty: not recorded)
    // Training is over: early stopped, or at least `max_epochs` completed.
    bool finished(int64_t max_epochs) const {
      return batch == 0 && (stopped_early || epochs >= max_epochs);
    }
  };
  // Reads a checkpoint's bookkeeping; throws zoo::Error for a bad file.
  static CheckpointInfo inspect(const std::filesystem::path& checkpoint);

  // Loads a checkpoint's model parameters into `model`; checks the hash
  // when `config_hash` is not empty, and with `window` that the checkpoint
  // was trained on windows of that shape (recorded from its training
  // batches): "trained on windows of T 30, F 50 at 10 Hz; this dataset's
  // windows are ...".
  static void load_model(Model& model, const std::filesystem::path& checkpoint,
                         const std::string& config_hash = {}, const WindowSpec* window = nullptr);

  // Writes `model`'s parameters and buffers as a checkpoint that
  // load_model() reads (no optimizer state; 0 epochs), atomically.
  static void save_model(Model& model, const std::filesystem::path& checkpoint,
                         const std::string& config_hash = {});

 private:
  TrainOptions options_;
  std::filesystem::path dir_;
  std::string config_hash_;
  std::ostream* progress_;
  std::ostream* log_;
  ProcessGroup* group_ = nullptr;
  WindowSpec window_;
  bool has_window_ = false;
  std::vector<std::shared_ptr<TrainHook>> extra_hooks_;
};

// Ctrl-C handling for long work: while a guard is alive, SIGINT sets a flag
// (a second Ctrl-C restores the default and kills at once).
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  static bool requested();
  static void request();  // for tests
  static void clear();
};

}  // namespace zoo
