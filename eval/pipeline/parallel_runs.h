#pragma once
// zoo run --jobs N: an experiment's runs as child processes, N at a time.
// Each child is `zoo run ... --only RUN --threads T` with its stdout and
// stderr in RUN/run.log; a run starts once the run it depends on (its
// stage_run) has finished. Ctrl-C is passed on to the children, which save
// their checkpoints, so the same command resumes.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace zoo::cli {

struct ChildRun {
  std::string name;
  std::vector<std::string> argv;  // argv[0] is the executable
  std::filesystem::path log;      // stdout and stderr of the child
  int depends_on = -1;            // index of a run that must finish first; -1 none
};

// Runs every child, at most `jobs` at once, with a line on stderr as each
// finishes (rate, ETA) unless quiet. Throws zoo::Error naming the first run that
// failed (with its log's last line) once the running ones have ended; no
// new run starts after a failure or a Ctrl-C.
void run_in_parallel(const std::vector<ChildRun>& runs, int jobs, bool quiet);

// In a child of run_in_parallel (ZOO_PARENT_PID set): a Ctrl-C of its own
// when the parent dies, so a killed `zoo run --jobs` leaves no run training
// on behind it (each saves its checkpoint and stops). main() calls it.
void stop_with_parent();

// Runs one child with this process's stderr (stdout discarded) and waits;
// a Ctrl-C meanwhile reaches the child (same process group) and this
// process waits for it. Returns its exit status (128 + signal if killed).
int run_child(const std::vector<std::string>& argv);

// `args` without the option `name` and its value ("--name V" or
// "--name=V"), so that the caller can pass its own.
std::vector<std::string> without_option(const std::vector<std::string>& args,
                                        const std::string& name);

// This process's environment for a child: `set` (name, value) replacing
// any of those names, and ZOO_PARENT_PID (stop_with_parent), as
// "NAME=VALUE" entries.
std::vector<std::string> child_environment(
    const std::vector<std::pair<std::string, std::string>>& set);

// The path of the running executable (/proc/self/exe).
std::string self_executable();

}  // namespace zoo::cli
