#include "parallel_runs.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <string_view>

#include <zoo/error.h>
#include <zoo/progress.h>
#include <zoo/trainer.h>

extern char** environ;

namespace zoo::cli {
namespace fs = std::filesystem;
namespace {

enum class State { kWaiting, kRunning, kDone, kFailed };

pid_t spawn(const ChildRun& run) {
  fs::create_directories(run.log.parent_path());
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, run.log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<char*> argv;
  for (const std::string& a : run.argv)
    argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  // Each child in its own process group: a Ctrl-C at the terminal reaches
  // the parent only, which passes it on once (a second SIGINT would stop a
  // child at once, without its checkpoint).
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attributes, 0);
  std::vector<std::string> env_text = child_environment({});
  std::vector<char*> env;
  for (std::string& e : env_text)
    env.push_back(e.data());
  env.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &actions, &attributes, argv.data(), env.data());
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  if (rc != 0)
    throw Error(
        fmt::format("run {}: cannot start {}: {}", run.name, run.argv[0], std::strerror(rc)));
  return pid;
}

// The last non-empty line of a child's log: its error message.
std::string last_line(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line)) {
    if (auto cr = line.rfind('\r'); cr != std::string::npos) line = line.substr(cr + 1);
    if (!line.empty()) last = line;
  }
  return last;
}

std::string exit_text(int status) {
  if (WIFEXITED(status)) return fmt::format("exit {}", WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return fmt::format("signal {}", WTERMSIG(status));
  return "stopped";
}

}  // namespace

void run_in_parallel(const std::vector<ChildRun>& runs, int jobs, bool quiet) {
  std::vector<State> state(runs.size(), State::kWaiting);
  std::map<pid_t, std::size_t> running;
  InterruptGuard guard;  // Ctrl-C: stop starting runs, let the children save
  bool forwarded = false;
  std::string first_failure;
  std::size_t done = 0;
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::chrono::steady_clock::time_point> started(runs.size());
  auto since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  while (true) {
    const bool stopping = !first_failure.empty() || InterruptGuard::requested();
    for (std::size_t i = 0; i < runs.size() && !stopping; ++i) {
      if (static_cast<int>(running.size()) >= jobs) break;
      const int dep = runs[i].depends_on;
      if (state[i] != State::kWaiting || (dep >= 0 && state[dep] != State::kDone)) continue;
      running[spawn(runs[i])] = i;
      state[i] = State::kRunning;
      started[i] = std::chrono::steady_clock::now();
      if (!quiet)
        std::cerr << fmt::format("run {}: started (log {})\n", runs[i].name, runs[i].log.string());
    }
    if (running.empty()) break;
    if (InterruptGuard::requested() && !forwarded) {
      for (const auto& [pid, i] : running)
        ::kill(pid, SIGINT);
      forwarded = true;
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw Error(
          fmt::format("zoo run --jobs: waiting for the runs failed: {}", std::strerror(errno)));
    }
    auto it = running.find(pid);
    if (it == running.end()) continue;
    const std::size_t i = it->second;
    running.erase(it);
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
      state[i] = State::kDone;
      ++done;
      // The ETA assumes the runs left take as long as the finished ones.
      const double elapsed = since(start);
      if (!quiet)
        std::cerr << fmt::format("run {}: done in {}; {}/{} runs in {}, {:.2f} runs/min, ETA {}\n",
                                 runs[i].name, clock_string(since(started[i])), done, runs.size(),
                                 clock_string(elapsed), 60.0 * done / elapsed,
                                 clock_string(elapsed / done * (runs.size() - done)));
    } else {
      state[i] = State::kFailed;
      if (first_failure.empty())
        first_failure =
            fmt::format("run {} failed ({}): {} (log {})", runs[i].name, exit_text(status),
                        last_line(runs[i].log), runs[i].log.string());
    }
  }
  if (InterruptGuard::requested())
    throw Error(
        "interrupted: the runs saved their checkpoints; run the same command again to "
        "continue");
  if (!first_failure.empty()) throw Error(first_failure);
}

std::vector<std::string> child_environment(
    const std::vector<std::pair<std::string, std::string>>& set) {
  std::vector<std::pair<std::string, std::string>> all = set;
  all.emplace_back("ZOO_PARENT_PID", std::to_string(::getpid()));
  std::vector<std::string> out;
  for (const auto& [name, value] : all)
    out.push_back(name + "=" + value);
  for (char** e = environ; *e; ++e) {
    const std::string_view entry(*e);
    const bool replaced = std::any_of(all.begin(), all.end(), [&](const auto& kv) {
      return entry.substr(0, kv.first.size() + 1) == kv.first + "=";
    });
    if (!replaced) out.emplace_back(*e);
  }
  return out;
}

void stop_with_parent() {
  const char* parent = std::getenv("ZOO_PARENT_PID");
  if (!parent) return;
  ::prctl(PR_SET_PDEATHSIG, SIGINT);
  // The parent may have died before the line above: then it is not ours.
  if (std::to_string(::getppid()) != parent) ::raise(SIGINT);
}

int run_child(const std::vector<std::string>& argv_text) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  std::vector<char*> argv;
  for (const std::string& a : argv_text)
    argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  InterruptGuard guard;  // the child handles Ctrl-C; this process waits for it
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw Error(fmt::format("cannot start {}: {}", argv_text[0], std::strerror(rc)));
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR)
      throw Error(fmt::format("waiting for {} failed: {}", argv_text[0], std::strerror(errno)));
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::vector<std::string> without_option(const std::vector<std::string>& args,
                                        const std::string& name) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == name) {
      ++i;  // and its value
    } else if (args[i].rfind(name + "=", 0) != 0) {
      out.push_back(args[i]);
    }
  }
  return out;
}

std::string self_executable() {
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec)
    throw Error(fmt::format("zoo run --jobs: cannot find the zoo executable: {}", ec.message()));
  return exe.string();
}

}  // namespace zoo::cli
