// zoo config check FILE: resolve a config (extends, --profile, --set),
// build what it describes so every component reads its keys, reject keys
// nobody read, and print the resolved config.
#include <iostream>

#include <zoo/error.h>

#include <zoo/datasets/dataset.h>

#include "commands.h"
#include "pipeline.h"

namespace zoo::cli {
namespace {

int run(const Command& self, const std::vector<std::string>& args) {
  CommonOptions common;
  std::string file;
  po::options_description desc("options");
  desc.add_options()("file", po::value<std::string>(&file)->required(), "config file (TOML)");
  add_common_options(desc, common);
  po::positional_options_description positional;
  positional.add("file", 1);
  po::variables_map vm;
  if (!parse(self, args, desc, positional, vm, common)) return kExitOk;
  apply_runtime(common);
  Session session(common);
  Config config = session.load_config(file, common);
  if (!config.has("model") && !config.has("dataset")) {
    throw Error(file + ": expected a [model] or a [dataset] table");
  }
  WindowSpec window;  // without a [dataset], the models are built for T 30, F 50 at 10 Hz
  if (config.has("dataset"))
    window = data::check_dataset_config(config.table("dataset"), &session.registries).window();
  if (config.has("model")) {
    session.registries.create_model(config, window);
    read_plan(config, window, common.seed, session.registries);  // [train] and [eval]
  }
  config.check_unused();
  std::cout << config.to_toml();
  info(common, file + ": OK");
  return kExitOk;
}

}  // namespace

Command config_check_command() {
  return make_command("config check", "FILE", "validate a config and print it fully resolved", run);
}

}  // namespace zoo::cli
