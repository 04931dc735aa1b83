#pragma once
// ExperimentRunner: executes an Experiment (experiment.h) on its dataset
// into a folder. On construction it opens the dataset, builds every model
// and reads every plan (a bad key in the last run stops the experiment
// before any training) and takes each run's training hash, a stage_run's
// trained model handed to the next run through the stage key its model's
// schema declares (Schema::stage). Then run() trains (unless done) and
// evaluates each run, serially or as --jobs child processes, and
// write_report() writes the manifest and the report.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <zoo/datasets/dataset.h>
#include <zoo/model.h>

#include "cli.h"
#include "experiment.h"
#include "pipeline.h"

namespace zoo::cli {

class ExperimentRunner {
 public:
  ExperimentRunner(Session& session, Experiment experiment, std::filesystem::path dir,
                   const CommonOptions& common);

  // Trains and evaluates the run `name` alone (--only; its stage_run must
  // be trained already).
  void run_one(const std::string& name);
  // Every run in order; with jobs > 1 as child processes `zoo ARGS --only
  // RUN --threads T`, at most `jobs` at a time, each after its stage_run.
  void run_all(int jobs, const std::vector<std::string>& args);
  // dir/manifest and dir/report.md (and the tables and figures); returns
  // the report's Markdown.
  std::string write_report() const;
  // Data-parallel ranks (zoo run --nproc): every rank walks the runs and
  // trains each on its part of the batches; rank 0 alone adopts
  // checkpoints, evaluates and writes. The group must outlive the runner.
  void set_process_group(ProcessGroup* group) { group_ = group; }

 private:
  void attach_stages();
  void execute(std::size_t i);

  Session& session_;
  Experiment x_;
  std::filesystem::path dir_, runs_root_;
  const CommonOptions& common_;
  data::OpenedDataset dataset_;
  std::vector<std::shared_ptr<Model>> models_;
  std::vector<RunPlan> plans_;
  std::vector<std::string> hashes_;  // training hash per run ("" for untrained models)
  std::vector<int> stage_of_;        // index of each run's stage_run, -1 for none
  ProcessGroup* group_ = nullptr;
};

}  // namespace zoo::cli
