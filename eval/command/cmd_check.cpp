// zoo check MODEL.toml [--checkpoint FILE] [--data DATASET.toml] [--layout
// all|lanes|nearest]: the conformance check of a model plugin (DESIGN §8,
// conformance.h) on hand-built highway scenes (layout "lanes", T 30, F 50
// at 10 Hz by default) and pedestrian scenes (layout "nearest", T 8, F 12 at
// 2.5 Hz, 12 agents by default), or on a dataset's test windows. One line
// per property, pass or fail with the measured number; exit 1 on a
// failure. With --layout all (the default without --checkpoint; with one:
// lanes, or the layout it was trained on) every layout is tried: one the
// model refuses when it is built (zoo::UnsupportedData: lane slots, road
// context) is reported as not taken, and at least one must be taken. With
// one --layout, a refusal is the error.
#include <fmt/format.h>

#include <iostream>

#include <zoo/datasets/loader.h>
#include <zoo/error.h>

#include <zoo/testing/check.h>
#include <zoo/testing/scenes.h>
#include "check_inputs.h"
#include "commands.h"
#include "pipeline.h"

namespace zoo::cli {
namespace {

// The hand-built scenes of `layout` with the --history, --future and --agents
// overrides.
check::SceneShape scene_shape(const std::string& layout, int64_t history, int64_t future,
                              int64_t agents) {
  check::SceneShape shape = layout == "nearest" ? check::pedestrian_shape() : check::SceneShape{};
  if (history != 0) shape.history = history;
  if (future != 0) shape.future = future;
  if (agents != 0) shape.agents = agents;
  if (shape.history < 2 || shape.future < 1 || shape.agents < 1 || shape.agents > 32)
    throw UsageError("--history >= 2, --future >= 1 and 1 <= --agents <= 32");
  return shape;
}

enum class Outcome { kPassed, kFailed, kNotTaken };

// Checks the model of `model_file` on `batch` (windows of `window`): the
// header line and one line per property.
Outcome check_on(Session& session, const std::string& model_file, const CommonOptions& common,
                 Config model_config, const Batch& batch, const WindowSpec& window,
                 const std::string& source, const std::string& checkpoint, bool may_refuse) {
  check::CheckInputs in = check_inputs(
      [&](uint64_t seed) {
        return build_model(session, model_config, window, seed, common.device);
      },
      model_config, batch, window, checkpoint, common.seed, common.device);
  // An unknown key or a checkpoint that does not fit stops here, before any property.
  std::shared_ptr<Model> probe;
  try {
    probe = in.build(in.seed);
  } catch (const UnsupportedData& refused) {
    if (!may_refuse) throw;
    std::cout << fmt::format("zoo check ({}): {}: not taken: {}\n", model_file, window.describe(),
                             refused.what());
    return Outcome::kNotTaken;
  }
  model_config.check_unused();
  if (!checkpoint.empty()) Trainer::load_model(*probe, checkpoint, {}, &window);

  std::cout << fmt::format("zoo check {} ({}): {}, {}{}\n", probe->name(), model_file, source,
                           window.describe(),
                           checkpoint.empty() ? "" : ", checkpoint " + checkpoint);
  const testing::CheckReport report{check::run_checks(in)};
  std::cout << report.summary(probe->name());
  return report.passed() ? Outcome::kPassed : Outcome::kFailed;
}

int run(const Command& self, const std::vector<std::string>& args) {
  CommonOptions common;
  std::string model_file, data_file, checkpoint;
  int64_t history = 0, future = 0, agents = 0;
  std::string layout;  // all; lanes with a checkpoint (one layout's)
  po::options_description desc("options");
  desc.add_options()("model", po::value<std::string>(&model_file)->required(), "model config")(
      "checkpoint", po::value<std::string>(&checkpoint), "trained parameters to check (best.pt)")(
      "data", po::value<std::string>(&data_file),
      "dataset config: real test windows instead of hand-built scenes")(
      "history", po::value<int64_t>(&history)->default_value(history),
      "T frames of the hand-built scenes")("future",
                                           po::value<int64_t>(&future)->default_value(future),
                                           "F frames of the hand-built scenes")(
      "layout", po::value<std::string>(&layout),
      "hand-built scenes: lanes (a highway, T 30, F 50 at 10 Hz), nearest (pedestrians, "
      "T 8, F 12 at 2.5 Hz) or all (each the model takes; the default without --checkpoint)")(
      "agents", po::value<int64_t>(&agents)->default_value(agents),
      "N slots of the nearest scenes (default 12)");
  add_common_options(desc, common);
  po::positional_options_description positional;
  positional.add("model", 1);
  po::variables_map vm;
  if (!parse(self, args, desc, positional, vm, common)) return kExitOk;
  if (layout.empty()) layout = checkpoint.empty() ? "all" : "lanes";
  if (layout != "lanes" && layout != "nearest" && layout != "all")
    throw UsageError("--layout: expected all, lanes or nearest, got '" + layout + "'");
  if (agents != 0 && layout == "lanes") throw UsageError("--agents is for --layout nearest");
  apply_runtime(common);
  Session session(common);

  if (!data_file.empty()) {
    RunConfigs configs = load_run_configs(session, model_file, data_file, common);
    data::OpenedDataset dataset = open_dataset(configs.dataset, common, session.registries);
    configs.dataset.check_unused();
    const Batch batch = check_dataset_batch(dataset);
    const std::string source =
        fmt::format("{} test windows of {}", batch.batch_size(), dataset.spec.name);
    return check_on(session, model_file, common, configs.model, batch, dataset.spec.window(),
                    source, checkpoint, false) == Outcome::kPassed
               ? kExitOk
               : kExitFailure;
  }
  const std::vector<std::string> layouts = layout == "all"
                                               ? std::vector<std::string>{"lanes", "nearest"}
                                               : std::vector<std::string>{layout};
  int taken = 0, failed = 0;
  for (const std::string& l : layouts) {
    const check::SceneShape shape =
        scene_shape(l, history, future, l == "nearest" ? agents : int64_t{0});
    Config model_config = session.load_config(model_file, common);
    model_config.mark_used("dataset");
    const Batch batch = check::scene_batch(kCheckWindows, shape, common.seed);
    const std::string source = fmt::format("{} hand-built {} windows", kCheckWindows,
                                           l == "nearest" ? "pedestrian" : "highway");
    const Outcome o = check_on(session, model_file, common, model_config, batch, shape.window(),
                               source, checkpoint, layouts.size() > 1);
    taken += o != Outcome::kNotTaken;
    failed += o == Outcome::kFailed;
  }
  if (taken == 0) throw Error(model_file + ": the model takes none of the layouts lanes, nearest");
  return failed == 0 ? kExitOk : kExitFailure;
}

}  // namespace

Command check_command() {
  return make_command("check", "MODEL.toml [--checkpoint FILE] [--data DATASET.toml]",
                      "the conformance check every model plugin passes (causality, masks, ...)",
                      run);
}

}  // namespace zoo::cli
