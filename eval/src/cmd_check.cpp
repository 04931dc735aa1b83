// zoo check MODEL.toml [--checkpoint FILE] [--data DATASET.toml]: the
// conformance check of a model plugin (DESIGN §8, conformance.h). One line
// per property, pass or fail with the measured number; exit 1 on a failure.
#include <fmt/format.h>

#include <iostream>

#include <zoo/datasets/loader.h>
#include <zoo/error.h>

#include <zoo/testing/check.h>
#include "check_inputs.h"
#include "commands.h"
#include "pipeline.h"

namespace zoo::cli {
namespace {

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
  Batch batch;
  std::string source;
  if (!data_file.empty()) {
    RunConfigs configs = load_run_configs(session, model_file, data_file, common);
    model_config = configs.model;
    data::OpenedDataset dataset = open_dataset(configs.dataset, common, session.registries);
    configs.dataset.check_unused();
    batch = check_dataset_batch(dataset);
    shape = {batch.history_frames(), batch.future_frames(), batch.dt};
    source = fmt::format("{} test windows of {}", batch.batch_size(), dataset.spec.name);
  } else {
    model_config = session.load_config(model_file, common);
    model_config.mark_used("dataset");
    batch = check::scene_batch(kCheckWindows, shape, common.seed);
    source = fmt::format("{} hand-built windows", kCheckWindows);
  }
  WindowSpec window;
  window.history = shape.history, window.future = shape.future, window.frame_rate = 1.0 / shape.dt;
  check::CheckInputs in = check_inputs(
      [&](uint64_t seed) {
        return build_model(session, model_config, window, seed, common.device);
      },
      model_config, batch, checkpoint, common.seed, common.device);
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
