#include "ranks.h"

#include <arpa/inet.h>
#include <fmt/format.h>
#include <netinet/in.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <thread>

#include <zoo/error.h>
#include <zoo/trainer.h>

#include "parallel_runs.h"

namespace zoo::cli {

namespace {

// A loopback port that nothing listens on now (the kernel's pick).
int free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) throw Error(fmt::format("--nproc: cannot open a socket: {}", std::strerror(errno)));
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  const bool ok = ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
                  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0;
  ::close(fd);
  if (!ok) throw Error(fmt::format("--nproc: no free loopback port: {}", std::strerror(errno)));
  return ntohs(a.sin_port);
}

pid_t start(const std::vector<std::string>& argv_text, std::vector<std::string> env_text) {
  std::vector<char*> argv, env;
  for (const std::string& a : argv_text)
    argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  for (std::string& e : env_text)
    env.push_back(e.data());
  env.push_back(nullptr);
  pid_t pid = 0;
  if (const int rc = posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), env.data()); rc)
    throw Error(fmt::format("--nproc: cannot start {}: {}", argv_text[0], std::strerror(rc)));
  return pid;
}

std::string status_text(int status) {
  if (WIFEXITED(status)) return fmt::format("exit {}", WEXITSTATUS(status));
  return fmt::format("signal {}", WTERMSIG(status));
}

}  // namespace

std::unique_ptr<ProcessGroup> join_ranks_from_environment() {
  const DistributedEnv env = DistributedEnv::from_environment();
  if (!env.distributed()) return nullptr;
  return std::make_unique<ProcessGroup>(env, std::chrono::seconds(env.timeout_seconds));
}

void check_nproc(int nproc) {
  if (nproc < 1) throw UsageError(fmt::format("--nproc: expected 1 or more, got {}", nproc));
  if (nproc > 1 && DistributedEnv::from_environment().distributed())
    throw UsageError("--nproc: this process is already one rank of several (WORLD_SIZE is set)");
}

void launch_ranks(const std::string& subcommand, const std::vector<std::string>& args, int nproc,
                  const CommonOptions& common) {
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = common.threads > 0 ? common.threads : std::max(1, cores / nproc);
  std::vector<std::string> base = without_option(without_option(args, "--nproc"), "--threads");
  base.insert(base.begin(), {self_executable(), subcommand});
  base.insert(base.end(), {"--threads", std::to_string(threads)});
  const std::string port = std::to_string(free_port());
  InterruptGuard guard;  // a Ctrl-C reaches the ranks; this process waits for them
  std::vector<pid_t> pids;
  for (int r = 0; r < nproc; ++r) {
    std::vector<std::string> argv = base;
    if (r > 0 && !common.quiet) argv.push_back("--quiet");
    pids.push_back(start(argv, child_environment({{"RANK", std::to_string(r)},
                                                  {"LOCAL_RANK", std::to_string(r)},
                                                  {"WORLD_SIZE", std::to_string(nproc)},
                                                  {"MASTER_ADDR", "127.0.0.1"},
                                                  {"MASTER_PORT", port}})));
  }
  // Wait for all; after the first failure the others have 30 s to see it
  // (their collectives fail at once when a peer is gone), then are killed.
  std::vector<std::string> failures;
  int running = nproc;
  auto deadline = std::chrono::steady_clock::time_point::max();
  while (running > 0) {
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid > 0) {
      for (int r = 0; r < nproc; ++r) {
        if (pids[static_cast<std::size_t>(r)] != pid) continue;
        pids[static_cast<std::size_t>(r)] = -1;
        --running;
        if (!(WIFEXITED(status) && WEXITSTATUS(status) == 0)) {
          failures.push_back(fmt::format("rank {} ({})", r, status_text(status)));
          if (deadline == std::chrono::steady_clock::time_point::max())
            deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
        }
      }
      continue;
    }
    if (pid < 0 && errno != EINTR && errno != ECHILD)
      throw Error(fmt::format("--nproc: waiting for the ranks failed: {}", std::strerror(errno)));
    if (std::chrono::steady_clock::now() > deadline) {
      for (pid_t p : pids)
        if (p > 0) ::kill(p, SIGKILL);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (!failures.empty())
    throw Error(fmt::format(
        "{} of {} ranks failed: {}{}", failures.size(), nproc, fmt::join(failures, ", "),
        subcommand == "eval" ? "" : "; the same command resumes from the last checkpoint"));
}

}  // namespace zoo::cli
