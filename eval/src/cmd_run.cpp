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

#include <algorithm>
#include <iostream>
#include <thread>

#include <zoo/error.h>
#include <zoo/runtime.h>

#include "commands.h"
#include "parallel_runs.h"
#include "pipeline.h"
#include "published.h"
#include "report.h"
#include "sweep.h"

namespace zoo::cli {
namespace fs = std::filesystem;
namespace {

struct RunSpec {
  std::string name;
  Config model;
  std::string stage_run;  // an earlier run that trains this model's stage
  uint64_t seed = 0;
  std::string column;  // the report column it belongs to (runs differing in seed only share one)
};

// Points model.stage at the finished run `stage` (its best checkpoint and the
// hash it was trained under, so a retrained stage retrains this run too).
void attach_stage(Config& model, const fs::path& stage_dir, const std::string& stage_hash) {
  auto quoted = [](const std::string& s) { return "\"" + s + "\""; };
  model.set("model.stage.checkpoint",
            quoted(fs::absolute(stage_dir / "checkpoint" / "best.pt").string()));
  model.set("model.stage.checkpoint_hash", quoted(stage_hash));
}

// experiment.intervals: the pairs of columns the report's intervals table
// shows (report_intervals.h); every name must be a column of the experiment.
//   [experiment.intervals]
//   baselines = ["cv", "vlstm"]     # each other column against the best of these
//   resamples = 1000                # paired bootstrap resamples (seeded)
//   seed = 0
//   [experiment.intervals.against]  # a column against each listed column
//   rhino = ["rhino-wo-hg", "rhino-wo-mm"]
Comparisons read_comparisons(const Config& e, const std::vector<RunSpec>& runs) {
  Comparisons c;
  const Config t = e.table("intervals");
  std::vector<std::string> columns;
  for (const RunSpec& r : runs)
    if (columns.empty() || columns.back() != r.column) columns.push_back(r.column);
  auto check = [&](const Config& table, const std::string& key, const std::string& name) {
    if (std::find(columns.begin(), columns.end(), name) == columns.end())
      table.fail(key, fmt::format("expected a column of the experiment ({}), got '{}'",
                                  fmt::join(columns, ", "), name));
  };
  c.baselines = t.get_string_list("baselines", {});
  for (const std::string& b : c.baselines)
    check(t, "baselines", b);
  c.resamples = t.get_int_at_least("resamples", 10, c.resamples);
  c.seed = static_cast<uint64_t>(t.get_int_at_least("seed", 0, 0));
  const Config against = t.table("against");
  for (const std::string& a : columns) {  // in column order
    if (!against.has(a)) continue;
    for (const std::string& b : against.get_string_list(a)) {
      check(against, a, b);
      if (b == a) against.fail(a, fmt::format("'{}' against itself", a));
      c.pairs.emplace_back(a, b);
    }
  }
  for (const std::string& k : against.keys())
    check(against, k, k);
  return c;
}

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
  int jobs = 1, dataset_index = -1;
  po::options_description desc("options");
  desc.add_options()("experiment", po::value<std::string>(&file)->required(), "experiment config")(
      "out", po::value<std::string>(&out), "output folder (default runs/EXPERIMENT)")(
      "jobs", po::value<int>(&jobs)->default_value(1),
      "runs at once, as child processes with --threads / N threads each")(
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
  apply_runtime(common);
  Session session(common);
  Config experiment = session.load_config(file, common);
  Config e = experiment.table("experiment");
  const std::string name = e.get_string("name");
  const uint64_t seed =
      vm["seed"].defaulted() ? static_cast<uint64_t>(e.get_int("seed", 0)) : common.seed;
  e.mark_used("seed");
  // experiment.seeds = [0, 1, 2]: every run once per seed, "<run>-seed<s>",
  // reported as mean +- std over the seeds (and instead of `seed`).
  std::vector<uint64_t> seeds{seed};
  if (e.has("seeds")) {
    if (e.has("seed")) e.fail("seeds", "expected either seed or seeds, got both");
    seeds.clear();
    for (int64_t s : e.get_int_list("seeds")) {
      if (s < 0) e.fail("seeds", fmt::format("expected integers >= 0, got {}", s));
      if (std::find(seeds.begin(), seeds.end(), static_cast<uint64_t>(s)) != seeds.end())
        e.fail("seeds", fmt::format("seed {} is listed twice", s));
      seeds.push_back(static_cast<uint64_t>(s));
    }
    if (seeds.empty()) e.fail("seeds", "expected at least one seed");
  }
  // experiment.published: a file of published figures to show beside ours (published.h).
  Published published;
  if (e.has("published")) published = read_published(e.get_path("published"));
  // experiment.datasets = [...]: the experiment once per dataset, each in
  // OUT/<dataset name>/ by `zoo run ... --dataset-index I`, then one report
  // with rows dataset x horizon (report_datasets.cpp).
  fs::path dataset_file;
  if (e.has("datasets")) {
    if (e.has("dataset")) e.fail("datasets", "expected either dataset or datasets, got both");
    const std::vector<fs::path> files = e.get_path_list("datasets");
    if (files.empty()) e.fail("datasets", "expected at least one dataset config");
    if (dataset_index < 0)
      return run_per_dataset(args, files, out.empty() ? fs::path("runs") / name : fs::path(out),
                             Manifest{name, common.profile, seeds, "", 0, {}, {}, {}, {}, {}},
                             common);
    if (dataset_index >= static_cast<int>(files.size()))
      throw UsageError(fmt::format("--dataset-index: expected 0 .. {}, got {}", files.size() - 1,
                                   dataset_index));
    dataset_file = files[static_cast<std::size_t>(dataset_index)];
  } else {
    if (dataset_index >= 0)
      throw UsageError("--dataset-index: the experiment has no experiment.datasets");
    dataset_file = e.get_path("dataset");
  }
  Config dataset_config = Config::load(dataset_file);
  if (e.has("dataset_overrides")) dataset_config.merge("dataset", e.table("dataset_overrides"));
  e.mark_used("dataset_overrides");
  for (const char* k : {"model", "train", "eval"})
    dataset_config.mark_used(k);

  const Sweep sweep = read_sweep(experiment.table("sweep"));
  const std::vector<std::string> listed = e.get_string_list("runs");
  if (!sweep.run.empty() && std::find(listed.begin(), listed.end(), sweep.run) == listed.end())
    experiment.table("sweep").fail(
        "run", fmt::format("expected a run listed in experiment.runs, got '{}'", sweep.run));
  std::vector<RunSpec> runs;
  for (const std::string& run_name : listed) {
    Config r = experiment.table("runs." + run_name);
    if (r.empty()) e.fail("runs", fmt::format("'{}' has no [runs.{}] table", run_name, run_name));
    // Each run (and each sweep point) reads its own copy of the model config.
    auto load_model = [&r] {
      Config model = Config::load(r.get_path("model"));
      if (std::string p = r.get_string("profile", ""); !p.empty()) model.apply_profile(p);
      if (r.has("overrides")) model.merge("", r.table("overrides"));
      r.mark_used("overrides");
      model.mark_used("dataset");
      return model;
    };
    std::string stage_run = r.get_string("stage_run", "");
    if (!stage_run.empty()) {
      bool earlier = false;  // (by column: with seeds, "giraffe" is giraffe-seed0, -seed1, ...)
      for (const RunSpec& s : runs)
        earlier = earlier || s.column == stage_run;
      if (!earlier)
        r.fail("stage_run",
               fmt::format("expected a run listed before '{}', got '{}'", run_name, stage_run));
    }
    std::vector<std::pair<std::string, std::vector<std::pair<std::string, std::string>>>> points{
        {run_name, {}}};
    if (run_name == sweep.run) {
      points.clear();
      for (const SweepPoint& point : sweep.points)
        points.push_back({run_name + "-" + point.label, point.assignments});
    }
    for (const auto& [column, assignments] : points) {
      for (uint64_t s : seeds) {
        Config model = load_model();
        for (const auto& [key, value] : assignments)
          model.set(key, value);
        const std::string suffix = seeds.size() > 1 ? fmt::format("-seed{}", s) : "";
        runs.push_back(
            {column + suffix, model, stage_run.empty() ? "" : stage_run + suffix, s, column});
      }
    }
  }
  if (runs.empty()) e.fail("runs", "expected at least one run");
  for (const std::string& k : experiment.table("runs").keys()) {
    if (std::find(listed.begin(), listed.end(), k) == listed.end())
      experiment.table("runs").fail(k, "a run not listed in experiment.runs");
  }
  const Comparisons comparisons = read_comparisons(e, runs);
  experiment.check_unused();

  const fs::path dir = out.empty() ? fs::path("runs") / name : fs::path(out);
  fs::path runs_root = fs::absolute(dir).lexically_normal();  // where sibling experiments live
  if (runs_root.filename().empty()) runs_root = runs_root.parent_path();
  runs_root = runs_root.parent_path();
  data::OpenedDataset dataset = open_dataset(dataset_config, common, session.registries);
  dataset_config.check_unused();
  // Build every model and read every plan before training anything, so a
  // bad key in the last run stops the experiment at once.
  std::vector<std::shared_ptr<Model>> models;
  std::vector<RunPlan> plans;
  for (RunSpec& r : runs) {
    models.push_back(build_model(session, r.model, r.seed, common.device));
    plans.push_back(read_plan(r.model, dataset.spec.windows.future, r.seed, session.registries));
    r.model.check_unused();
  }
  // Each run's training hash, in order: a run with a stage_run is trained
  // on that run's best checkpoint, named with the hash it is trained under.
  std::vector<std::string> hashes(runs.size());
  std::vector<int> stage_of(runs.size(), -1);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    RunSpec& r = runs[i];
    if (!r.stage_run.empty()) {
      for (std::size_t j = 0; j < i; ++j)
        if (runs[j].name == r.stage_run) stage_of[i] = static_cast<int>(j);
      if (stage_of[i] < 0 || hashes[stage_of[i]].empty())
        throw Error(
            fmt::format("run {}: stage_run '{}' is not a trained model", r.name, r.stage_run));
      attach_stage(r.model, dir / r.stage_run, hashes[stage_of[i]]);
    }
    if (models[i]->trainable()) hashes[i] = training_hash(r.model, dataset, r.seed);
  }

  // Trains (unless its checkpoint is complete) and evaluates run i.
  auto execute = [&](std::size_t i) {
    RunSpec& r = runs[i];
    if (stage_of[i] >= 0) {
      const fs::path stage = dir / r.stage_run / "checkpoint" / "best.pt";
      if (!fs::exists(stage))
        throw Error(
            fmt::format("run {}: its stage_run '{}' is not trained yet ({} is missing); "
                        "run the experiment without --only first",
                        r.name, r.stage_run, stage.string()));
      models[i] = build_model(session, r.model, r.seed, common.device);
    }
    Model& model = *models[i];
    const fs::path run_dir = dir / r.name;
    info(common, fmt::format("run {} ({}/{}): model {}", r.name, i + 1, runs.size(), model.name()));
    write_file_atomic(run_dir / "config.toml", resolved_run_config({r.model, dataset_config}));
    eval::EvaluationInfo about{model.name(), dataset.spec.name, "test", model.notes(), {}, {}};
    if (model.trainable()) {
      adopt_trained_checkpoint(run_dir, hashes[i], plans[i].train.epochs, runs_root, common);
      TrainOutcome outcome =
          train_model(model, plans[i], hashes[i], dataset, run_dir, false, common);
      Trainer::load_model(model, outcome.best, hashes[i]);
      about.training = training_summary(run_dir / "checkpoint" / "last.pt", plans[i].train);
    }
    write_run_results(run_dir, evaluate_model(model, plans[i], dataset, data::Split::kTest, common),
                      about);
  };
  if (!only.empty()) {
    for (std::size_t i = 0; i < runs.size(); ++i)
      if (runs[i].name == only) {
        execute(i);
        return kExitOk;
      }
    std::vector<std::string> names;
    for (const RunSpec& r : runs)
      names.push_back(r.name);
    throw UsageError(fmt::format("--only: expected one of the experiment's runs ({}), got '{}'",
                                 fmt::join(names, ", "), only));
  }
  if (jobs > 1) {
    // Child processes, each `zoo run ... --only RUN` with its share of the threads.
    const int threads =
        std::max(1, (common.threads > 0
                         ? common.threads
                         : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))) /
                        std::min<int>(jobs, static_cast<int>(runs.size())));
    std::vector<std::string> base =
        without_option(without_option(without_option(args, "--jobs"), "--threads"), "--only");
    base.insert(base.begin(), {self_executable(), "run"});
    std::vector<ChildRun> children;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      std::vector<std::string> argv = base;
      argv.insert(argv.end(), {"--only", runs[i].name, "--threads", std::to_string(threads)});
      children.push_back({runs[i].name, argv, dir / runs[i].name / "run.log", stage_of[i]});
    }
    info(common,
         fmt::format("{} runs, {} at a time, --threads {} each", runs.size(), jobs, threads));
    run_in_parallel(children, jobs, common.quiet);
  } else {
    for (std::size_t i = 0; i < runs.size(); ++i)
      execute(i);
  }
  Manifest manifest{name, common.profile, seeds, dataset.spec.name, dataset.spec.frame_rate, {},
                    {},   published,      {},    comparisons};
  for (const RunSpec& r : runs) {
    manifest.runs.push_back(r.name);
    if (manifest.columns.empty() || manifest.columns.back().first != r.column)
      manifest.columns.push_back({r.column, {}});
    manifest.columns.back().second.push_back(r.name);
  }
  write_manifest(dir, manifest);
  std::cout << write_report(dir);
  info(common, fmt::format("report: {}", (dir / "report.md").string()));
  return kExitOk;
}

}  // namespace

Command run_command() {
  return make_command("run", "EXPERIMENT.toml [--profile P] [--out DIR] [--jobs N]",
                      "train and evaluate every run of an experiment, write the report", run);
}

}  // namespace zoo::cli
