#include "zoo/plugin_loader.h"

#include <fmt/format.h>

#include <algorithm>
#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "zoo/error.h"
#include "zoo/plugin.h"

namespace zoo {
namespace fs = std::filesystem;

namespace {

bool has_elf_header(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  char magic[4] = {};
  in.read(magic, 4);
  return in.gcount() == 4 && magic[0] == 0x7f && magic[1] == 'E' && magic[2] == 'L' &&
         magic[3] == 'F';
}

// dlerror() text, cut to its first line.
std::string first_line(const std::string& s) {
  return s.substr(0, s.find('\n'));
}

}  // namespace

PluginLoader::PluginLoader(Registries& registries) : registries_(registries) {}
PluginLoader::~PluginLoader() = default;

const PluginInfo* PluginLoader::load_file(const fs::path& file) {
  const std::string where = "plugin " + file.string();
  std::error_code ec;
  if (!fs::exists(file, ec)) throw Error(where + ": file not found");
  if (!fs::is_regular_file(file, ec)) throw Error(where + ": not a regular file");
  if (!has_elf_header(file)) throw Error(where + ": not a shared library (no ELF header)");
  for (const PluginInfo& p : plugins_) {
    if (fs::equivalent(p.file, file, ec)) return nullptr;  // already loaded
  }

  auto library = std::make_shared<boost::dll::shared_library>();
  try {
    library->load(file, boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local);
  } catch (const std::exception& e) {
    throw Error(
        fmt::format("{}: cannot be loaded as a shared library: {}", where, first_line(e.what())));
  }
  if (!library->has(kPluginEntryName)) {
    throw Error(
        fmt::format("{}: a shared library without the zoo plugin entry '{}' "
                    "(not a zoo plugin, or built without ZOO_PLUGIN)",
                    where, kPluginEntryName));
  }
  PluginEntry* entry = library->get_alias<PluginEntry>(kPluginEntryName);
  const PluginManifest* m = entry ? entry() : nullptr;
  if (!m) throw Error(where + ": its zoo plugin entry returned no manifest");

  // The ABI number is read before anything else of the manifest is trusted.
  if (m->abi_version != ZOO_PLUGIN_ABI_VERSION) {
    throw Error(
        fmt::format("{}: built for zoo plugin ABI {}, this zoo has ABI {}; rebuild the "
                    "plugin against this zoo",
                    where, m->abi_version, ZOO_PLUGIN_ABI_VERSION));
  }
  if (!m->name || !m->version || !m->torch_version || !m->register_components) {
    throw Error(where +
                ": its manifest is incomplete (name, version, LibTorch version and "
                "register function are required)");
  }
  if (std::string(m->torch_version) != TORCH_VERSION) {
    throw Error(
        fmt::format("{} ('{}'): built with LibTorch {}, this zoo uses LibTorch {}; rebuild "
                    "the plugin",
                    where, m->name, m->torch_version, TORCH_VERSION));
  }
  for (const PluginInfo& p : plugins_) {
    if (p.name != m->name) continue;
    // The same file twice (a folder named twice on the path) is loaded once;
    // two files of one name are an error: which one would run is not
    // something a user should have to guess.
    std::error_code same_ec;
    if (fs::equivalent(p.file, file, same_ec)) return nullptr;
    throw Error(
        fmt::format("plugin '{}' is found twice: {} and {}; remove or rename one (the "
                    "name is set in its ZOO_PLUGIN line)",
                    m->name, p.file.string(), file.string()));
  }

  // Register into a staging set first: a duplicate name then adds nothing.
  Registries staging;
  const std::string origin = fmt::format("plugin '{}' ({})", m->name, file.string());
  try {
    m->register_components(staging);
  } catch (const std::exception& e) {
    throw Error(fmt::format("{}: registering its components failed: {}", origin, e.what()));
  }
  PluginInfo info;
  info.name = m->name;
  info.version = m->version;
  info.description = m->description ? m->description : "";
  info.torch_version = m->torch_version;
  info.abi_version = m->abi_version;
  info.file = file;
  staging.for_each([&](auto& registry) {
    for (auto& [name, e] : registry.entries()) {
      e.library = library;
      e.origin = origin;
      info.components.emplace_back(registry.kind(), name);
    }
  });
  registries_.merge(std::move(staging));
  libraries_.push_back(library);
  plugins_.push_back(std::move(info));
  return &plugins_.back();
}

void PluginLoader::load(const fs::path& dir_or_file) {
  std::error_code ec;
  if (!fs::exists(dir_or_file, ec)) {
    throw Error("plugin path " + dir_or_file.string() + ": no such file or folder");
  }
  if (!fs::is_directory(dir_or_file, ec)) {
    load_file(dir_or_file);
    return;
  }
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir_or_file, ec)) {
    if (e.is_regular_file() && e.path().extension() == ".so") files.push_back(e.path());
  }
  if (ec) throw Error("plugin folder " + dir_or_file.string() + ": " + ec.message());
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files)
    load_file(f);
}

void PluginLoader::load_search_path(const std::vector<std::string>& cli_dirs) {
  std::vector<fs::path> path = search_path(cli_dirs);
  for (std::size_t i = 0; i < path.size(); ++i) {
    // Only what the user named must exist; the install's folder may not.
    std::error_code ec;
    if (i + 1 == path.size() && !fs::exists(path[i], ec)) continue;
    load(path[i]);
  }
}

std::vector<fs::path> PluginLoader::search_path(const std::vector<std::string>& cli_dirs) {
  std::vector<fs::path> out(cli_dirs.begin(), cli_dirs.end());
  if (const char* env = std::getenv("ZOO_PLUGIN_PATH")) {
    std::stringstream in(env);
    std::string item;
    while (std::getline(in, item, ':')) {
      if (!item.empty()) out.emplace_back(item);
    }
  }
  out.push_back(installed_plugin_dir());
  return out;
}

fs::path PluginLoader::installed_plugin_dir() {
  // libzoo_core sits in <prefix>/lib both in the build tree and installed.
  std::error_code ec;
  fs::path lib_dir = fs::weakly_canonical(boost::dll::this_line_location().parent_path(), ec);
  return lib_dir / "zoo" / "plugins";
}

}  // namespace zoo
