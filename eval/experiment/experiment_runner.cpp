#include "experiment_runner.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <thread>

#include <zoo/error.h>
#include <zoo/runtime.h>
#include <zoo/trainer.h>

#include "parallel_runs.h"
#include "ranks.h"
#include "report.h"
#include "run_timing.h"

namespace zoo::cli {
namespace fs = std::filesystem;
namespace {

// The TOML text of a string value.
std::string toml_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// The folder holding sibling experiments (where adopt_trained_checkpoint looks).
fs::path runs_root_of(const fs::path& dir) {
  fs::path root = fs::absolute(dir).lexically_normal();
  if (root.filename().empty()) root = root.parent_path();
  return root.parent_path();
}

}  // namespace

ExperimentRunner::ExperimentRunner(Session& session, Experiment experiment, fs::path dir,
                                   const CommonOptions& common)
    : session_(session),
      x_(std::move(experiment)),
      dir_(std::move(dir)),
      runs_root_(runs_root_of(dir_)),
      common_(common),
      dataset_(open_dataset(x_.dataset, common, session.registries)) {
  x_.dataset.check_unused();
  for (RunSpec& r : x_.runs) {
    models_.push_back(
        build_model(session_, r.model, dataset_.spec.window(), r.seed, common_.device));
    plans_.push_back(read_plan(r.model, dataset_.spec.window(), r.seed, session_.registries));
    r.model.check_unused();
  }
  attach_stages();
}

// Each run's training hash, in order: a run with a stage_run is trained on
// that run's best checkpoint, handed over through the stage key its model
// declares, with the hash the stage was trained under (so a retrained stage
// retrains this run too).
void ExperimentRunner::attach_stages() {
  const std::size_t n = x_.runs.size();
  hashes_.assign(n, "");
  stage_of_.assign(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    RunSpec& r = x_.runs[i];
    if (!r.stage_run.empty()) {
      for (std::size_t j = 0; j < i; ++j)
        if (x_.runs[j].name == r.stage_run) stage_of_[i] = static_cast<int>(j);
      if (stage_of_[i] < 0 || hashes_[stage_of_[i]].empty())
        throw Error(
            fmt::format("run {}: stage_run '{}' is not a trained model", r.name, r.stage_run));
      const std::string model = r.model.table("model").get_string("name");
      const KeySpec* stage =
          session_.registries.models.entry(model).schema.first_of(KeyType::kStage);
      if (!stage)
        throw Error(
            fmt::format("run {}: stage_run needs a model that declares a stage key "
                        "(zoo::Schema::stage); model '{}' declares none",
                        r.name, model));
      const fs::path best = fs::absolute(dir_ / r.stage_run / "checkpoint" / "best.pt");
      r.model.set("model." + stage->name + ".checkpoint", toml_string(best.string()));
      r.model.set("model." + stage->name + ".checkpoint_hash", toml_string(hashes_[stage_of_[i]]));
    }
    if (models_[i]->trainable()) hashes_[i] = training_hash(r.model, dataset_, r.seed);
  }
}

// Trains run i (unless its checkpoint is complete) and evaluates it.
void ExperimentRunner::execute(std::size_t i) {
  RunSpec& r = x_.runs[i];
  if (stage_of_[i] >= 0) {  // rebuilt now that its stage is trained
    const fs::path stage = dir_ / r.stage_run / "checkpoint" / "best.pt";
    if (std::error_code ec; !fs::exists(stage, ec))
      throw Error(
          fmt::format("run {}: its stage_run '{}' is not trained yet ({} is missing); "
                      "run the experiment without --only first",
                      r.name, r.stage_run, stage.string()));
    models_[i] = build_model(session_, r.model, dataset_.spec.window(), r.seed, common_.device);
  }
  Model& model = *models_[i];
  const fs::path run_dir = dir_ / r.name;
  info(common_,
       fmt::format("run {} ({}/{}): model {}", r.name, i + 1, x_.runs.size(), model.name()));
  const bool leader = leads(group_);
  if (leader)
    write_file_atomic(run_dir / "config.toml", resolved_run_config({r.model, x_.dataset}));
  eval::EvaluationInfo about{model.name(),
                             dataset_.spec.name,
                             "test",
                             model.notes(),
                             {},
                             {},
                             precision_name(plans_[i].precision)};
  if (model.trainable()) {
    if (leader)
      adopt_trained_checkpoint(run_dir, hashes_[i], plans_[i].train.epochs, runs_root_, common_);
    if (group_) group_->barrier();  // every rank then sees the same checkpoints
    TrainOutcome outcome =
        train_model(model, plans_[i], hashes_[i], dataset_, run_dir, false, common_, group_);
    Trainer::load_model(model, outcome.best, hashes_[i]);
  }
  std::vector<double> epoch_seconds;  // of the checkpoint's every epoch, for timing.json
  if (model.trainable() && leader) {
    const Trainer::CheckpointInfo info = Trainer::inspect(run_dir / "checkpoint" / "last.pt");
    about.training = training_summary(info, plans_[i].train);
    for (const CurvePoint& p : info.curve)
      epoch_seconds.push_back(p.seconds);
  }
  // Every rank evaluates its share of the batches; rank 0 scores and writes.
  const auto evaluation_start = std::chrono::steady_clock::now();
  const ScoredSplit scored =
      evaluate_model(model, plans_[i], dataset_, data::Split::kTest, common_, group_);
  const double evaluation_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - evaluation_start).count();
  if (!leader) return;
  write_run_results(run_dir, scored, about);
  write_run_timing(run_dir, run_timing(epoch_seconds, evaluation_seconds, current_threads()));
}

void ExperimentRunner::run_one(const std::string& name) {
  for (std::size_t i = 0; i < x_.runs.size(); ++i)
    if (x_.runs[i].name == name) return execute(i);
  throw UsageError(fmt::format("--only: expected one of the experiment's runs ({}), got '{}'",
                               fmt::join(x_.run_names(), ", "), name));
}

void ExperimentRunner::run_all(int jobs, const std::vector<std::string>& args) {
  if (group_ && jobs > 1) throw UsageError("--jobs and --nproc: one or the other");
  if (jobs <= 1) {
    for (std::size_t i = 0; i < x_.runs.size(); ++i)
      execute(i);
    return;
  }
  // Child processes, each `zoo run ... --only RUN` with its share of the threads.
  const int cores = common_.threads > 0
                        ? common_.threads
                        : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = std::max(1, cores / std::min<int>(jobs, static_cast<int>(x_.runs.size())));
  std::vector<std::string> base =
      without_option(without_option(without_option(args, "--jobs"), "--threads"), "--only");
  base.insert(base.begin(), {self_executable(), "run"});
  std::vector<ChildRun> children;
  for (std::size_t i = 0; i < x_.runs.size(); ++i) {
    std::vector<std::string> argv = base;
    argv.insert(argv.end(), {"--only", x_.runs[i].name, "--threads", std::to_string(threads)});
    children.push_back({x_.runs[i].name, argv, dir_ / x_.runs[i].name / "run.log", stage_of_[i]});
  }
  info(common_,
       fmt::format("{} runs, {} at a time, --threads {} each", x_.runs.size(), jobs, threads));
  run_in_parallel(children, jobs, common_.quiet);
}

std::string ExperimentRunner::write_report() const {
  write_manifest(dir_, x_.manifest(common_.profile, dataset_.spec.name, dataset_.spec.frame_rate));
  std::string md = cli::write_report(dir_);
  info(common_, fmt::format("report: {}", (dir_ / "report.md").string()));
  return md;
}

}  // namespace zoo::cli
