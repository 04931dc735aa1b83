#pragma once
// Runs the `zoo` binary (ZOO_BINARY) and captures its exit code and output.
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "test_util.h"

namespace zoo::test {

struct Result {
  int code = -1;
  std::string out, err;
  int err_lines() const {
    int n = 0;
    for (char c : err)
      n += c == '\n';
    return n;
  }
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `zoo ARGS` with stdin closed; `env` is prepended (VAR=value ...).
inline Result run_zoo(const std::string& args, const std::string& env = "") {
  zoo::test::TempDir dir;
  std::string cmd = env + " " + ZOO_BINARY + " " + args + " > " + (dir.path / "out").string() +
                    " 2> " + (dir.path / "err").string() + " < /dev/null";
  int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(dir.path / "out");
  r.err = slurp(dir.path / "err");
  return r;
}

}  // namespace zoo::test
