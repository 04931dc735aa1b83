#pragma once
// Experiment: an experiment file parsed and validated once, before anything
// is read or trained: its name, seeds, dataset(s), published figures, the
// runs (one per listed run, sweep point and seed, each with its own model
// config) and the report's comparisons. The file's keys are documented at
// the top of cmd_run.cpp and in configs/experiments/README.md;
// ExperimentRunner (experiment_runner.h) executes one.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <zoo/config.h>
#include <zoo/schema.h>

#include "published.h"
#include "published_scenes.h"
#include "report.h"

namespace zoo::cli {

struct RunSpec {
  std::string name;       // "rhino-seed1", "rhino-dim64"
  Config model;           // the run's own model config (profile, overrides, sweep point)
  std::string stage_run;  // an earlier run whose trained model is this one's stage
  uint64_t seed = 0;
  std::string column;  // the report column (runs differing in their seed only share one)
};

// The [experiment] table's keys (zoo config schema experiment); `name`
// (required) besides them.
Schema experiment_schema();

struct Experiment {
  std::string name;
  std::vector<uint64_t> seeds;
  Published published;
  std::vector<PublishedScenes> published_scenes;  // experiment.published_scenes
  // experiment.datasets: the experiment once per dataset (each in OUT/<its
  // name>/); experiment.dataset: one file.
  std::vector<std::filesystem::path> dataset_files;
  bool per_dataset = false;
  Config dataset;  // the dataset config of this process, dataset_overrides merged
  std::vector<RunSpec> runs;
  Comparisons comparisons;

  // Reads and checks every key of `file` (an experiment config, --profile
  // and --set applied). `seed` is --seed when given (else experiment.seed);
  // `dataset_index` picks one of experiment.datasets (-1: none, the parent
  // of a per-dataset experiment, which reads no runs). Any key nobody read
  // is an error here.
  static Experiment read(const Config& file, std::optional<uint64_t> seed, int dataset_index);

  // The runs' names, in order.
  std::vector<std::string> run_names() const;
  // What the report reads back: the runs, their columns, seeds, published
  // figures and comparisons, on the dataset `dataset` at `frame_rate`.
  Manifest manifest(const std::string& profile, const std::string& dataset,
                    double frame_rate) const;
};

}  // namespace zoo::cli
