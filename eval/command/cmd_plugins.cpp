// zoo plugins [--json]: the plugins on the search path and their components.
#include <fmt/format.h>

#include <iostream>

#include <zoo/json.h>
#include <zoo/version.h>

#include "commands.h"

namespace zoo::cli {
namespace {

// The registry entry's description and declared schema of component (kind, name).
struct Described {
  std::string description;
  Schema schema;
};
Described describe(const Registries& r, const std::string& kind, const std::string& name) {
  Described out;
  r.for_each([&](const auto& registry) {
    if (registry.kind() != kind || !registry.has(name)) return;
    out = {registry.entry(name).description, registry.entry(name).schema};
  });
  return out;
}

int run(const Command& self, const std::vector<std::string>& args) {
  CommonOptions common;
  bool json = false;
  po::options_description desc("options");
  desc.add_options()("json", po::bool_switch(&json), "print one JSON object on stdout");
  add_common_options(desc, common);
  po::variables_map vm;
  if (!parse(self, args, desc, {}, vm, common)) return kExitOk;
  apply_runtime(common);
  Session session(common);
  const auto& plugins = session.loader.plugins();

  if (json) {
    JsonWriter w;
    w.begin_object().key("zoo_version").value(ZOO_VERSION);
    w.key("plugin_abi").value(ZOO_PLUGIN_ABI_VERSION);
    w.key("search_path").begin_array();
    for (const auto& p : PluginLoader::search_path(common.plugin_dirs))
      w.value(p.string());
    w.end_array().key("plugins").begin_array();
    for (const PluginInfo& p : plugins) {
      w.begin_object().key("name").value(p.name).key("version").value(p.version);
      w.key("abi").value(p.abi_version).key("torch").value(p.torch_version);
      w.key("file").value(p.file.string()).key("description").value(p.description);
      w.key("components").begin_array();
      for (const auto& [kind, name] : p.components) {
        w.begin_object().key("kind").value(kind).key("name").value(name);
        const Described d = describe(session.registries, kind, name);
        // "schema": the declared keys ([]: the factory's reads are its schema).
        w.key("description").value(d.description).key("schema").raw(d.schema.to_json());
        w.end_object();
      }
      w.end_array().end_object();
    }
    w.end_array().end_object();
    std::cout << w.str() << "\n";
    return kExitOk;
  }
  if (plugins.empty()) std::cout << "no plugins found\n";
  for (const PluginInfo& p : plugins) {
    std::cout << fmt::format("{} {} (ABI {}, LibTorch {})  {}\n  {}\n", p.name, p.version,
                             p.abi_version, p.torch_version, p.file.string(), p.description);
    for (const auto& [kind, name] : p.components) {
      std::cout << fmt::format("    {:<14} {:<18} {}\n", kind, name,
                               describe(session.registries, kind, name).description);
    }
  }
  return kExitOk;
}

}  // namespace

Command plugins_command() {
  return make_command("plugins", "[--json]",
                      "list the plugins found and the components each registers", run);
}

}  // namespace zoo::cli
