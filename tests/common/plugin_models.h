#pragma once
// The shipped plugins loaded into one set of registries, and models built
// from a few TOML lines with a fixed torch seed (the model suites).
#include <torch/torch.h>

#include <cstdint>
#include <memory>
#include <string>

#include <zoo/config.h>
#include <zoo/plugin_loader.h>

namespace zoo::test {

struct PluginModels {
  zoo::Registries registries;
  zoo::PluginLoader loader{registries};
  PluginModels() {
    torch::set_num_threads(1);
    loader.load(ZOO_TEST_PLUGIN_DIR);
  }
  // Model `name` built from `keys` (TOML lines of [model]) for windows of
  // `window` after torch::manual_seed(seed); the config names itself
  // "<name>.toml".
  std::shared_ptr<zoo::Model> build(const std::string& name, const std::string& keys = "",
                                    uint64_t seed = 0, const zoo::WindowSpec& window = {}) {
    zoo::Config c = zoo::Config::parse("[model]\nname = '" + name + "'\n" + keys, name + ".toml");
    torch::manual_seed(seed);
    auto model = registries.create_model(c, window);
    c.check_unused();
    return model;
  }
};

}  // namespace zoo::test
