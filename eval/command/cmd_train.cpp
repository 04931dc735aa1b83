// zoo train MODEL.toml --data DATASET.toml [--out DIR] [--resume] [--nproc N]
#include <fmt/format.h>

#include <iostream>

#include <zoo/runtime.h>

#include "commands.h"
#include "pipeline.h"
#include "ranks.h"

namespace zoo::cli {
namespace {

int run(const Command& self, const std::vector<std::string>& args) {
  CommonOptions common;
  std::string model_file, data_file, out;
  bool resume = false;
  int nproc = 1;
  po::options_description desc("options");
  desc.add_options()("model", po::value<std::string>(&model_file)->required(), "model config")(
      "data", po::value<std::string>(&data_file)->required(), "dataset config")(
      "out", po::value<std::string>(&out), "output folder (default runs/train/MODEL-DATASET)")(
      "resume", po::bool_switch(&resume), "continue from OUT/checkpoint/last.pt")(
      "nproc", po::value<int>(&nproc)->default_value(1),
      "data-parallel ranks on this machine, --threads each (0: the cores / N)");
  add_common_options(desc, common);
  po::positional_options_description positional;
  positional.add("model", 1);
  po::variables_map vm;
  if (!parse(self, args, desc, positional, vm, common)) return kExitOk;
  check_nproc(nproc);
  if (nproc > 1) {
    launch_ranks("train", args, nproc, common);
    return kExitOk;
  }
  apply_runtime(common);
  const std::unique_ptr<ProcessGroup> group = join_ranks_from_environment();
  Session session(common);
  RunConfigs configs = load_run_configs(session, model_file, data_file, common);
  data::OpenedDataset dataset = open_dataset(configs.dataset, common, session.registries);
  auto model =
      build_model(session, configs.model, dataset.spec.window(), common.seed, common.device);
  const std::filesystem::path dir = out.empty()
                                        ? std::filesystem::path("runs/train") /
                                              fmt::format("{}-{}", model->name(), dataset.spec.name)
                                        : std::filesystem::path(out);
  RunPlan plan = read_plan(configs.model, dataset.spec.window(), common.seed, session.registries);
  configs.model.check_unused();
  configs.dataset.check_unused();
  TrainOutcome outcome =
      train_model(*model, plan, training_hash(configs.model, dataset, common.seed), dataset, dir,
                  resume, common, group.get());
  if (!leads(group.get())) return kExitOk;  // rank 0 writes the outputs
  write_file_atomic(dir / "config.toml", resolved_run_config(configs));
  std::cout << fmt::format("{}: {}\n", outcome.trained ? "trained" : "reused",
                           outcome.best.string());
  return kExitOk;
}

}  // namespace

Command train_command() {
  return make_command("train", "MODEL.toml --data DATASET.toml [--out DIR] [--resume] [--nproc N]",
                      "train a model; checkpoints, train.log and config.toml in OUT", run);
}

}  // namespace zoo::cli
