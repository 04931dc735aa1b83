#pragma once
// Shared pieces of the `zoo` subcommands: the common flags of DESIGN §9,
// argument parsing with usage errors (exit 2), and the session that loads
// plugins and configs.
#include <boost/program_options.hpp>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <zoo/config.h>
#include <zoo/plugin_loader.h>
#include <zoo/registry.h>

namespace zoo::cli {

namespace po = boost::program_options;

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

struct CommonOptions {
  int threads = 0;  // 0 = all cores
  std::string device = "cpu";
  uint64_t seed = 0;
  std::vector<std::string> plugin_dirs;
  std::vector<std::string> sets;
  std::string profile;
  bool quiet = false;
  bool help = false;
};

// Thrown for a usage error; main prints it with the command's usage line.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Command {
  std::string name;     // "plugins", "config check"
  std::string args;     // "[--json]", "FILE"
  std::string summary;  // one line for `zoo --help`
  std::function<int(const std::vector<std::string>& args)> run;
};

// A Command whose run calls `run(command, args)`.
Command make_command(std::string name, std::string args, std::string summary,
                     int (*run)(const Command& self, const std::vector<std::string>& args));

// Adds the common flags to `desc`, bound to `common`.
void add_common_options(po::options_description& desc, CommonOptions& common);

// Parses `args` against `desc` and the positional names; throws UsageError.
// Returns false when --help was given (the caller prints help and exits 0).
bool parse(const Command& command, const std::vector<std::string>& args,
           po::options_description& desc, const po::positional_options_description& positional,
           po::variables_map& vm, const CommonOptions& common);

// Applies --threads and --device; logs unless --quiet.
void apply_runtime(const CommonOptions& common);

// Prints "zoo NAME ARGS" help with the options to stdout.
void print_help(const Command& command, const po::options_description& desc);

// Info lines on stderr, silenced by --quiet.
void info(const CommonOptions& common, const std::string& line);

// Plugins and config of one invocation.
struct Session {
  Registries registries;
  PluginLoader loader{registries};
  explicit Session(const CommonOptions& common);
  // Loads FILE, applies --profile then each --set.
  Config load_config(const std::string& file, const CommonOptions& common) const;
};

}  // namespace zoo::cli
