#include "cli.h"

#include <fmt/format.h>

#include <ATen/Context.h>

#include <iostream>

#include <zoo/datasets/readers.h>
#include <zoo/error.h>
#include <zoo/eval/metrics.h>
#include <zoo/runtime.h>

namespace zoo::cli {

Command make_command(std::string name, std::string args, std::string summary,
                     int (*run)(const Command&, const std::vector<std::string>&)) {
  Command c{std::move(name), std::move(args), std::move(summary), {}};
  c.run = [c, run](const std::vector<std::string>& a) { return run(c, a); };
  return c;
}

void add_common_options(po::options_description& desc, CommonOptions& c) {
  desc.add_options()("help,h", po::bool_switch(&c.help), "show this help")(
      "threads", po::value<int>(&c.threads)->default_value(0), "LibTorch threads (0 = all cores)")(
      "device", po::value<std::string>(&c.device)->default_value("cpu"), "cpu or cuda")(
      "seed", po::value<uint64_t>(&c.seed)->default_value(0), "random seed")(
      "plugin-dir", po::value<std::vector<std::string>>(&c.plugin_dirs)->composing(),
      "plugin folder or file, searched before ZOO_PLUGIN_PATH (repeatable)")(
      "set", po::value<std::vector<std::string>>(&c.sets)->composing(),
      "config override key=value, value in TOML (repeatable)")(
      "profile", po::value<std::string>(&c.profile), "apply the config's [profile.NAME] table")(
      "quiet", po::bool_switch(&c.quiet), "no progress or info lines on stderr");
}

bool parse(const Command& command, const std::vector<std::string>& args,
           po::options_description& desc, const po::positional_options_description& positional,
           po::variables_map& vm, const CommonOptions& common) {
  try {
    po::store(po::command_line_parser(args).options(desc).positional(positional).run(), vm);
    if (vm.count("help") && vm["help"].as<bool>()) {
      print_help(command, desc);
      return false;
    }
    po::notify(vm);
  } catch (const po::error& e) {
    throw UsageError(e.what());
  }
  (void)common;
  return true;
}

void apply_runtime(const CommonOptions& c) {
  if (c.device != "cpu" && c.device != "cuda") {
    throw UsageError(fmt::format("--device: expected cpu or cuda, got '{}'", c.device));
  }
  if (c.threads < 0) {
    throw UsageError(fmt::format("--threads: expected 0 (all cores) or more, got {}", c.threads));
  }
  if (c.device == "cuda" && !at::hasCUDA()) {
    throw Error(
        "--device cuda: this LibTorch was built without CUDA support (or no GPU is visible)");
  }
  set_threads(c.threads);
}

void print_help(const Command& command, const po::options_description& desc) {
  std::cout << "usage: zoo " << command.name << " " << command.args << "\n"
            << command.summary << "\n\n"
            << desc << "\n";
}

void info(const CommonOptions& common, const std::string& line) {
  if (!common.quiet) std::cerr << line << "\n";
}

Session::Session(const CommonOptions& common) {
  // The built-in components first: a plugin cannot shadow them.
  data::register_builtin_readers(registries);
  eval::register_builtin_metrics(registries);
  register_builtin_training(registries);
  loader.load_search_path(common.plugin_dirs);
}

Config Session::load_config(const std::string& file, const CommonOptions& common) const {
  Config config = Config::load(file);
  if (!common.profile.empty()) config.apply_profile(common.profile);
  for (const std::string& s : common.sets)
    config.set_assignment(s);
  return config;
}

}  // namespace zoo::cli
