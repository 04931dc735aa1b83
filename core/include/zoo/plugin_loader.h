#pragma once
// PluginLoader: finds plugin libraries, checks their manifest and registers
// their components into a Registries. Every error is one zoo::Error line
// naming the file. Libraries stay loaded while the loader, a registry entry
// or any object created from one is alive, whichever lasts longest.
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "zoo/registry.h"

namespace zoo {

struct PluginInfo {
  std::string name;
  std::string version;
  std::string description;
  std::string torch_version;
  int abi_version = 0;
  std::filesystem::path file;
  std::vector<std::pair<std::string, std::string>> components;  // (kind, name)
};

class PluginLoader {
 public:
  explicit PluginLoader(Registries& registries);
  ~PluginLoader();

  // Loads one plugin file. The same file again is skipped and nullptr is
  // returned; another file with the name of a loaded plugin is an error
  // naming both files.
  const PluginInfo* load_file(const std::filesystem::path& file);
  // A directory: every *.so directly in it, in name order. A file: load_file.
  void load(const std::filesystem::path& dir_or_file);
  // Loads everything on search_path(cli_dirs).
  void load_search_path(const std::vector<std::string>& cli_dirs);

  const std::vector<PluginInfo>& plugins() const { return plugins_; }

  // --plugin-dir entries, then ZOO_PLUGIN_PATH (':'-separated), then the
  // plugin folder beside libzoo_core (lib/zoo/plugins, build and install).
  static std::vector<std::filesystem::path> search_path(const std::vector<std::string>& cli_dirs);
  static std::filesystem::path installed_plugin_dir();

 private:
  Registries& registries_;
  std::vector<PluginInfo> plugins_;
  std::vector<std::shared_ptr<void>> libraries_;
};

}  // namespace zoo
