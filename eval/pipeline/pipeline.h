#pragma once
// The steps shared by zoo train, eval, run and bench: open a dataset from
// its config, build a seeded model, train it, evaluate it. Each writes what
// it makes atomically and reports progress on stderr.
#include <filesystem>
#include <memory>
#include <string>

#include <zoo/config.h>
#include <zoo/datasets/dataset.h>
#include <zoo/datasets/loader.h>
#include <zoo/eval/evaluation.h>
#include <zoo/model.h>
#include <zoo/precision.h>
#include <zoo/trainer.h>

#include "cli.h"

namespace zoo {
class ProcessGroup;
}

namespace zoo::cli {

// A model config and a dataset config, resolved (--profile, --set) and read.
struct RunConfigs {
  Config model;    // [model], [train], [eval]
  Config dataset;  // [dataset]
};

// Loads both files; each --set goes to the dataset config when its key
// starts with "dataset.", to the model config otherwise.
RunConfigs load_run_configs(const Session& session, const std::string& model_file,
                            const std::string& dataset_file, const CommonOptions& common);

// The [model] table of `config` built for windows of `window` with torch
// seeded by `seed`, on `device`.
std::shared_ptr<Model> build_model(Session& session, const Config& config, const WindowSpec& window,
                                   uint64_t seed, const std::string& device);

// Opens the dataset (cache or build) with the reader `registries` has for
// its format, logging to stderr unless quiet.
data::OpenedDataset open_dataset(const Config& dataset, const CommonOptions& common,
                                 Registries& registries);

// What identifies a trained model: the model and train tables, the
// dataset's cache key and the seed.
std::string training_hash(const Config& model_config, const data::OpenedDataset& dataset,
                          uint64_t seed);

// Everything a run reads from the [train] and [eval] tables, read up front
// so that a bad or unknown key stops the run before any training.
struct RunPlan {
  TrainOptions train;
  data::LoaderOptions train_loader;  // batch_size, max_windows
  int64_t val_max_windows = 0;
  // [train] augment = "rotate" (augment.h): the training windows turned.
  bool rotate = false;
  data::LoaderOptions eval_loader;  // [eval] batch_size, max_windows
  eval::Horizons horizons;
  double miss_threshold = 2.0;
  eval::Conventions conventions;              // [eval] best_of, min_ade_at
  PredictOptions predict;                     // [eval] samples, target_only
  Precision precision = Precision::kFloat32;  // [eval] precision: of the products at evaluation
  // With the batch index, seeds torch before each evaluated batch (sampling models).
  uint64_t seed = 0;
  // [eval] metrics beyond the built-in ones (which eval::Evaluation always
  // computes), each built from `registries` with its table [eval.NAME].
  std::vector<std::pair<std::string, std::shared_ptr<Metric>>> metrics;
};
// The built-in metrics, computed by eval::Evaluation: the default of [eval]
// metrics, and always computed (the reports read them).
const std::vector<std::string>& builtin_metric_names();
// `window`: the dataset's (the horizons must fit its F; metrics are built for it).
// The [eval] table's keys (zoo config schema eval).
Schema eval_schema();

RunPlan read_plan(const Config& model_config, const WindowSpec& window, uint64_t seed,
                  Registries& registries);

struct TrainOutcome {
  bool trained = false;  // false: an existing complete checkpoint was reused
  TrainResult result;
  std::filesystem::path best;  // checkpoint to evaluate
};

// Trains into dir/checkpoint (best.pt, last.pt), appending to dir/train.log.
// An existing complete checkpoint with the same hash is reused; an
// incomplete one (interrupted) is resumed; `resume` demands one. With a
// process group (data-parallel ranks), rank 0 alone writes train.log and
// the checkpoints; every rank trains on its part of each batch.
TrainOutcome train_model(Model& model, const RunPlan& plan, const std::string& hash,
                         const data::OpenedDataset& dataset, const std::filesystem::path& dir,
                         bool resume, const CommonOptions& common, ProcessGroup* group = nullptr);

// Before training into `dir`: when dir has no checkpoint of `hash` (none,
// or another config's), a run folder of the same name in a sibling experiment under
// `runs_root` (runs_root/*/NAME/checkpoint) that has one is copied in, so an
// identical run (the GIRAFFE stage of every RHINO experiment on one dataset
// and profile) trains once. Returns the folder copied from, or "".
std::filesystem::path adopt_trained_checkpoint(const std::filesystem::path& dir,
                                               const std::string& hash, int64_t epochs,
                                               const std::filesystem::path& runs_root,
                                               const CommonOptions& common);

// How the training of a last.pt (Trainer::inspect) went, for metrics.json.
eval::TrainingSummary training_summary(const Trainer::CheckpointInfo& info,
                                       const TrainOptions& options);

// A model's scores on a split, and which windows they cover (indices in
// the dataset's window set, in the order they were scored).
struct ScoredSplit {
  eval::Evaluation evaluation;
  std::vector<int64_t> windows;
  std::map<std::string, MetricResult> metrics;  // RunPlan::metrics' results
};

// Scores `model` on `split` (evaluate.cpp). Torch's RNG is seeded before
// each batch from the plan's seed and the batch's index, so a sampling
// model's scores depend on the seed alone. With a process group the
// batches are shared among the ranks and rank 0 returns the scores, equal
// to one process's; the other ranks return an empty evaluation.
ScoredSplit evaluate_model(Model& model, const RunPlan& plan, const data::OpenedDataset& dataset,
                           data::Split split, const CommonOptions& common,
                           ProcessGroup* group = nullptr);

// A run's results, each written atomically: dir/metrics.json and, beside
// it, dir/window_errors.csv (eval::WindowErrors: what `zoo report`'s paired
// bootstrap reads).
void write_run_results(const std::filesystem::path& dir, const ScoredSplit& scored,
                       const eval::EvaluationInfo& info);

std::string split_name(data::Split split);
data::Split parse_split(const std::string& name);

// config.toml of a run: both configs, resolved, in one file that
// `zoo train config.toml --data config.toml` reads back.
std::string resolved_run_config(const RunConfigs& configs);

}  // namespace zoo::cli
