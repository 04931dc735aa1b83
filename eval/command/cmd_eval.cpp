// zoo eval MODEL.toml --data DATASET.toml [--checkpoint FILE] [--json] [--split test] [--nproc N]
#include <fmt/format.h>

#include <iostream>

#include <zoo/error.h>

#include "commands.h"
#include "pipeline.h"
#include "ranks.h"
#include "report.h"

namespace zoo::cli {
namespace {

int run(const Command& self, const std::vector<std::string>& args) {
  CommonOptions common;
  std::string model_file, data_file, checkpoint, split = "test", precision;
  bool json = false;
  int nproc = 1;
  po::options_description desc("options");
  desc.add_options()("model", po::value<std::string>(&model_file)->required(), "model config")(
      "data", po::value<std::string>(&data_file)->required(), "dataset config")(
      "checkpoint", po::value<std::string>(&checkpoint), "trained parameters (best.pt)")(
      "split", po::value<std::string>(&split), "train, val or test (default test)")(
      "json", po::bool_switch(&json), "print one JSON object on stdout")(
      "precision", po::value<std::string>(&precision),
      "fp32, bf16, bf16-recurrent (the GRUs' products only) or auto: the matrix products "
      "(default: [eval] precision, else fp32)")(
      "nproc", po::value<int>(&nproc)->default_value(1),
      "ranks on this machine sharing the batches, --threads each (0: the cores / N); the "
      "scores equal one process's with as many threads");
  add_common_options(desc, common);
  po::positional_options_description positional;
  positional.add("model", 1);
  po::variables_map vm;
  if (!parse(self, args, desc, positional, vm, common)) return kExitOk;
  const data::Split which = parse_split(split);
  check_nproc(nproc);
  apply_runtime(common);
  Session session(common);
  RunConfigs configs = load_run_configs(session, model_file, data_file, common);
  data::OpenedDataset dataset = open_dataset(configs.dataset, common, session.registries);
  const WindowSpec window = dataset.spec.window();
  auto model = build_model(session, configs.model, window, common.seed, common.device);
  if (model->trainable()) {
    if (checkpoint.empty()) {
      throw UsageError(
          fmt::format("model '{}' has parameters: --checkpoint FILE is required", model->name()));
    }
    Trainer::load_model(*model, checkpoint, {}, &window);
  }
  RunPlan plan = read_plan(configs.model, dataset.spec.window(), common.seed, session.registries);
  try {
    if (!precision.empty()) plan.precision = precision_from_name(precision, "--precision");
  } catch (const Error& e) {
    throw UsageError(e.what());
  }
  configs.model.check_unused();
  configs.dataset.check_unused();
  // A bad flag, config or checkpoint has stopped this process before any
  // rank starts; each rank then does the same and evaluates its share.
  if (nproc > 1) {
    launch_ranks("eval", args, nproc, common);
    return kExitOk;
  }
  const std::unique_ptr<ProcessGroup> group = join_ranks_from_environment();
  const ScoredSplit scored = evaluate_model(*model, plan, dataset, which, common, group.get());
  if (!leads(group.get())) return kExitOk;  // rank 0 prints the scores
  eval::EvaluationInfo about{model->name(),
                             dataset.spec.name,
                             split,
                             model->notes(),
                             {},
                             {},
                             precision_name(plan.precision)};
  about.metrics = scored.metrics;
  const std::string metrics = scored.evaluation.to_json(about);
  if (json) {
    std::cout << metrics << "\n";
  } else {
    std::cout << metrics_table(parse_json(metrics, "metrics"));
  }
  return kExitOk;
}

}  // namespace

Command eval_command() {
  return make_command("eval",
                      "MODEL.toml --data DATASET.toml [--checkpoint FILE] [--json] [--nproc N]",
                      "score a model on a dataset split (default test)", run);
}

}  // namespace zoo::cli
