// zoo run EXPERIMENT.toml [--profile P] [--out DIR] [--jobs N]: train (unless
// done) and evaluate every run of an experiment on its dataset, then write
// the report. --jobs N runs N runs at once as child processes (`zoo run ...
// --only RUN`, parallel_runs.h) with --threads split between them: each run
// computes exactly what one process computes with that many threads. (A
// model trained with another thread count ends a little apart: float sums
// in another order, amplified by training.)
//
//   [experiment]
//   name = "quick"
//   dataset = "../datasets/synthetic.toml"
//   # or datasets = ["a.toml", "b.toml"]: the experiment per dataset, in
//   # OUT/<dataset name>/, and one report with rows dataset x horizon
//   runs = ["cv", "vlstm"]            # report columns, in this order
//   seeds = [0, 1, 2]                 # (instead of seed) every run per seed, mean +- std
//   published = "../paper/ngsim-baselines.toml"  # figures shown beside ours (published.h)
//   published_scenes = ["../paper/ethucy-best-of-20.toml"]  # with datasets: other
//                                     # papers' ADE / FDE per scene (published_scenes.h)
//   [experiment.dataset_overrides]    # merged over the dataset's [dataset]
//   [runs.vlstm]
//   model = "../models/vlstm.toml"
//   profile = "quick"                 # the model config's [profile.quick]
//   [runs.vlstm.overrides.train]      # merged over the model config
//   [runs.rhino]
//   model = "../models/rhino.toml"
//   stage_run = "giraffe"             # an earlier run whose best checkpoint is this
//                                     # model's stage (model.stage.checkpoint)
//   [sweep]                           # one run per value of some keys (sweep.h)
//   run = "rhino"
//   key = "model.dim"
//   values = [64, 128, 256]
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <iostream>
#include <optional>

#include <zoo/error.h>
#include <zoo/runtime.h>

#include "commands.h"
#include "experiment.h"
#include "experiment_runner.h"
#include "parallel_runs.h"
#include "ranks.h"
#include "report.h"

namespace zoo::cli {
namespace fs = std::filesystem;
namespace {

// The parent of an experiment on several datasets: one child per dataset
// into dir/<dataset name>, then the manifest and the report by dataset.
int run_per_dataset(const std::vector<std::string>& args, const std::vector<fs::path>& files,
                    const fs::path& dir, Manifest manifest, const CommonOptions& common) {
  for (const fs::path& f : files) {
    Config c = Config::load(f);
    const std::string dataset = c.table("dataset").get_string("name");
    for (const auto& [seen, folder] : manifest.datasets)
      if (seen == dataset)
        throw Error(fmt::format("{}: dataset name '{}' is used by another of experiment.datasets",
                                f.string(), dataset));
    manifest.datasets.emplace_back(dataset, dataset);
  }
  // Published per-scene figures name our datasets: a file naming none of
  // them would show empty columns.
  for (const PublishedScenes& p : manifest.published_scenes) {
    std::vector<std::string> ours;
    bool any = false;
    for (const auto& [name, folder] : manifest.datasets) {
      ours.push_back(name);
      any = any || std::find(p.datasets.begin(), p.datasets.end(), name) != p.datasets.end();
    }
    if (!any)
      throw Error(
          fmt::format("{}: published_scenes.datasets: expected names of "
                      "experiment.datasets ({}), got {}",
                      p.file, fmt::join(ours, ", "), fmt::join(p.datasets, ", ")));
  }
  std::vector<std::string> base =
      without_option(without_option(without_option(args, "--out"), "--dataset-index"), "--only");
  base.insert(base.begin(), {self_executable(), "run"});
  for (std::size_t i = 0; i < files.size(); ++i) {
    const auto& [dataset, folder] = manifest.datasets[i];
    info(common, fmt::format("dataset {} ({}/{}): {}", dataset, i + 1, files.size(),
                             (dir / folder).string()));
    std::vector<std::string> argv = base;
    argv.insert(argv.end(),
                {"--dataset-index", std::to_string(i), "--out", (dir / folder).string()});
    if (int rc = run_child(argv); rc != 0) return rc;  // the child said why
  }
  write_manifest(dir, manifest);
  std::cout << write_report(dir);
  info(common, fmt::format("report: {}", (dir / "report.md").string()));
  return kExitOk;
}

int run(const Command& self, const std::vector<std::string>& args) {
  CommonOptions common;
  std::string file, out, only;
  int jobs = 1, dataset_index = -1, nproc = 1;
  po::options_description desc("options");
  desc.add_options()("experiment", po::value<std::string>(&file)->required(), "experiment config")(
      "out", po::value<std::string>(&out), "output folder (default runs/EXPERIMENT)")(
      "jobs", po::value<int>(&jobs)->default_value(1),
      "runs at once, as child processes with --threads / N threads each")(
      "nproc", po::value<int>(&nproc)->default_value(1),
      "data-parallel ranks on this machine for each training, --threads each (0: the cores / N)")(
      "only", po::value<std::string>(&only),
      "train and evaluate only this run (its stage_run trained already); no report")(
      "dataset-index", po::value<int>(&dataset_index),
      "with experiment.datasets: only the I-th dataset (0 first), as a one-dataset experiment");
  add_common_options(desc, common);
  po::positional_options_description positional;
  positional.add("experiment", 1);
  po::variables_map vm;
  if (!parse(self, args, desc, positional, vm, common)) return kExitOk;
  if (jobs < 1) throw UsageError(fmt::format("--jobs: expected 1 or more, got {}", jobs));
  check_nproc(nproc);
  if (nproc > 1 && jobs > 1) throw UsageError("--jobs and --nproc: one or the other");
  apply_runtime(common);
  Session session(common);
  const std::optional<uint64_t> seed =
      vm["seed"].defaulted() ? std::nullopt : std::optional<uint64_t>(common.seed);
  Experiment experiment = Experiment::read(session.load_config(file, common), seed, dataset_index);
  const fs::path dir = out.empty() ? fs::path("runs") / experiment.name : fs::path(out);
  if (experiment.per_dataset && dataset_index < 0) {
    // One child `zoo run --dataset-index I` per dataset, one after the
    // other; with --nproc each child starts its own ranks.
    if (DistributedEnv::from_environment().distributed())
      throw Error(fmt::format(
          "{}: an experiment over several datasets runs one dataset at a time: start the "
          "ranks of each with --dataset-index I, or use zoo run --nproc N",
          file));
    return run_per_dataset(args, experiment.dataset_files, dir,
                           Manifest{experiment.name,
                                    common.profile,
                                    experiment.seeds,
                                    "",
                                    0,
                                    {},
                                    {},
                                    {},
                                    experiment.published_scenes,
                                    {},
                                    {}},
                           common);
  }
  if (nproc > 1) {
    launch_ranks("run", args, nproc, common);
    return kExitOk;
  }
  const std::unique_ptr<ProcessGroup> group = join_ranks_from_environment();
  ExperimentRunner runner(session, std::move(experiment), dir, common);
  runner.set_process_group(group.get());
  if (!only.empty()) {
    runner.run_one(only);
    return kExitOk;
  }
  runner.run_all(jobs, args);
  if (leads(group.get())) std::cout << runner.write_report();
  return kExitOk;
}

}  // namespace

Command run_command() {
  return make_command("run", "EXPERIMENT.toml [--profile P] [--out DIR] [--jobs N | --nproc N]",
                      "train and evaluate every run of an experiment, write the report", run);
}

}  // namespace zoo::cli
