// zoo: the command line. `zoo SUBCOMMAND [options]`; exit codes 0 success,
// 1 failure (one line on stderr), 2 usage error.
#include <fmt/format.h>

#include <iostream>

#include <zoo/cpu.h>
#include <zoo/error.h>
#include <zoo/runtime.h>
#include <zoo/text.h>
#include <zoo/version.h>

#include "commands.h"
#include "parallel_runs.h"

namespace {

using zoo::cli::Command;

std::vector<Command> all_commands() {
  using namespace zoo::cli;
  return {plugins_command(),       config_check_command(), config_schema_command(),
          data_simulate_command(), data_stats_command(),   train_command(),
          eval_command(),          run_command(),          report_command(),
          bench_command(),         check_command(),        demo_command()};
}

void print_usage(std::ostream& out, const std::vector<Command>& commands) {
  out << "usage: zoo SUBCOMMAND [options]   (zoo SUBCOMMAND --help for its options)\n\n"
         "subcommands:\n";
  for (const Command& c : commands) {
    out << fmt::format("  {:<32} {}\n", c.name + " " + c.args, c.summary);
  }
  out << "\ncommon options: --threads N, --device cpu|cuda, --seed S, --plugin-dir DIR,\n"
         "  --set key=value, --profile NAME, --quiet\n";
}

}  // namespace

int main(int argc, char** argv) {
  zoo::keep_freed_memory();  // before anything allocates (runtime.h says why)
  zoo::cli::stop_with_parent();
  std::vector<std::string> args(argv + 1, argv + argc);
  const std::vector<Command> commands = all_commands();
  if (args.empty()) {
    print_usage(std::cerr, commands);
    return zoo::cli::kExitUsage;
  }
  if (args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    print_usage(std::cout, commands);
    return zoo::cli::kExitOk;
  }
  if (args[0] == "--version") {
    std::cout << "zoo " << ZOO_VERSION << " (plugin ABI " << ZOO_PLUGIN_ABI_VERSION << ")\n";
    return zoo::cli::kExitOk;
  }

  // A command's name has one or two words ("plugins", "config check").
  const Command* command = nullptr;
  std::size_t words = 0;
  for (const Command& c : commands) {
    std::size_t n = c.name.find(' ') == std::string::npos ? 1 : 2;
    std::string given = args[0] + (n == 2 && args.size() > 1 ? " " + args[1] : "");
    if (given == c.name) command = &c, words = n;
  }
  if (!command) {
    std::vector<std::string> names;
    for (const Command& c : commands)
      names.push_back(c.name);
    std::string hint = zoo::closest_match(args[0], names);
    for (const Command& c : commands) {
      if (c.name.rfind(args[0] + " ", 0) == 0) hint = c.name;  // "config" -> "config check"
    }
    std::cerr << "zoo: unknown subcommand '" << args[0] << "'"
              << (hint.empty() ? "" : " (did you mean '" + hint + "'?)") << "\n"
              << "usage: zoo SUBCOMMAND [options]   (zoo --help lists them)\n";
    return zoo::cli::kExitUsage;
  }
  args.erase(args.begin(), args.begin() + static_cast<std::ptrdiff_t>(words));
  try {
    zoo::cpu::apply_environment();  // ZOO_CPU_FEATURES, ZOO_KERNELS (zoo/cpu.h)
    return command->run(args);
  } catch (const zoo::cli::UsageError& e) {
    std::cerr << "zoo " << command->name << ": " << e.what() << "\n"
              << "usage: zoo " << command->name << " " << command->args << "   (zoo "
              << command->name << " --help)\n";
    return zoo::cli::kExitUsage;
  } catch (const zoo::Error& e) {
    std::cerr << e.what() << "\n";
    return zoo::cli::kExitFailure;
  } catch (const std::exception& e) {
    // Exceptions from LibTorch carry a backtrace after the first line.
    std::string what = e.what();
    std::cerr << "zoo " << command->name << ": " << what.substr(0, what.find('\n')) << "\n";
    return zoo::cli::kExitFailure;
  }
}
