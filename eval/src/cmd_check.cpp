// zoo check MODEL.toml [--checkpoint FILE] [--data DATASET.toml]: the
// conformance check of a model plugin (DESIGN §8, conformance.h). One line
// per property, pass or fail with the measured number; exit 1 on a failure.
#include <fmt/format.h>

#include <iostream>

#include <zoo/datasets/loader.h>
#include <zoo/error.h>

#include <zoo/testing/check.h>
#include "commands.h"
#include "pipeline.h"

namespace zoo::cli {
namespace {

constexpr int64_t kWindows = 64;

// The first kWindows windows of the dataset's test split (or of all of it).
Batch dataset_batch(const data::OpenedDataset& dataset) {
  auto indices = data::split_indices(dataset.set, data::Split::kTest, 0, 0);
  if (indices.empty()) indices = data::split_indices(dataset.set, data::Split::kTrain, 0, 0);
  if (indices.empty()) throw Error(fmt::format("dataset {}: no windows", dataset.spec.name));
  if (indices.size() > static_cast<std::size_t>(kWindows)) indices.resize(kWindows);
  data::LoaderOptions o;
  o.batch_size = kWindows, o.shuffle = false;
  data::WindowLoader loader(dataset.set, indices, dataset.spec.windows, o);
  return loader.batch(0, 0);
}

int run(const Command& self, const std::vector<std::string>& args) {
  CommonOptions common;
  std::string model_file, data_file, checkpoint;
  int64_t history = 30, future = 50;
  po::options_description desc("options");
  desc.add_options()("model", po::value<std::string>(&model_file)->required(), "model config")(
      "checkpoint", po::value<std::string>(&checkpoint), "trained parameters to check (best.pt)")(
      "data", po::value<std::string>(&data_file),
      "dataset config: real test windows instead of hand-built scenes")(
      "history", po::value<int64_t>(&history)->default_value(history),
      "T frames of the hand-built scenes")("future",
                                           po::value<int64_t>(&future)->default_value(future),
                                           "F frames of the hand-built scenes");
  add_common_options(desc, common);
  po::positional_options_description positional;
  positional.add("model", 1);
  po::variables_map vm;
  if (!parse(self, args, desc, positional, vm, common)) return kExitOk;
  if (history < 2 || future < 1) throw UsageError("--history >= 2 and --future >= 1");
  apply_runtime(common);
  Session session(common);

  check::SceneShape shape{history, future, 0.1};
  Config model_config;
  check::CheckInputs in;
  std::string source;
  if (!data_file.empty()) {
    RunConfigs configs = load_run_configs(session, model_file, data_file, common);
    model_config = configs.model;
    data::OpenedDataset dataset = open_dataset(configs.dataset, common, session.registries);
    configs.dataset.check_unused();
    in.batch = dataset_batch(dataset);
    shape = {in.batch.history_frames(), in.batch.future_frames(), in.batch.dt};
    source = fmt::format("{} test windows of {}", in.batch.batch_size(), dataset.spec.name);
  } else {
    model_config = session.load_config(model_file, common);
    model_config.mark_used("dataset");
    in.batch = check::scene_batch(kWindows, shape, common.seed);
    source = fmt::format("{} hand-built windows", kWindows);
  }
  const int64_t epochs = TrainOptions::from_config(model_config.table("train")).epochs;
  model_config.mark_used("train"), model_config.mark_used("eval");
  WindowSpec window;
  window.history = shape.history, window.future = shape.future, window.frame_rate = 1.0 / shape.dt;
  in.build = [&](uint64_t seed) {
    return build_model(session, model_config, window, seed, common.device);
  };
  in.checkpoint = checkpoint;
  in.edges = check::edge_scenes(shape);
  in.epochs = epochs > 1 ? std::vector<int64_t>{0, epochs - 1} : std::vector<int64_t>{0};
  in.seed = common.seed;
  if (common.device == "cuda") {
    in.batch = in.batch.to(at::kCUDA);
    for (check::EdgeScene& e : in.edges)
      e.batch = e.batch.to(at::kCUDA);
  }
  // An unknown key or a checkpoint that does not fit stops here, before any property.
  auto probe = in.build(in.seed);
  model_config.check_unused();
  if (!checkpoint.empty()) Trainer::load_model(*probe, checkpoint, {}, &window);

  std::cout << fmt::format("zoo check {} ({}): {}, T {}, F {}{}\n", probe->name(), model_file,
                           source, shape.history, shape.future,
                           checkpoint.empty() ? "" : ", checkpoint " + checkpoint);
  const testing::CheckReport report{check::run_checks(in)};
  std::cout << report.summary(probe->name());
  return report.passed() ? kExitOk : kExitFailure;
}

}  // namespace

Command check_command() {
  return make_command("check", "MODEL.toml [--checkpoint FILE] [--data DATASET.toml]",
                      "the conformance check every model plugin passes (causality, masks, ...)",
                      run);
}

}  // namespace zoo::cli
