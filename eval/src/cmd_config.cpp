// zoo config check FILE: resolve a config (extends, --profile, --set),
// build what it describes so every component reads its keys, reject keys
// nobody read, and print the resolved config.
#include <iostream>

#include <zoo/error.h>

#include "commands.h"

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
  if (!config.has("model")) {
    throw Error(file + ": expected a [model] table (zoo config check reads model configs)");
  }
  session.registries.create_model(config);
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
