// Every subcommand given a path that is missing, a folder where a file
// belongs, a file where a folder belongs, or unreadable (issue 20): exit 1
// with one line naming the path (2 with the usage line for a usage error),
// never a crash or another exit code.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <vector>

#include "cli_runner.h"
#include "test_util.h"

namespace {

const std::string kSource = ZOO_TEST_SOURCE_DIR;

struct BadPath {
  std::string what, path;
};

void expect_one_line_naming(const std::string& args, const std::string& path) {
  const zoo::test::Result r = zoo::test::run_zoo(args + " --threads 1 --quiet");
  SCOPED_TRACE("zoo " + args);
  EXPECT_TRUE(r.code == 1 || r.code == 2) << r.code << " " << r.err;
  EXPECT_EQ(r.err_lines(), r.code == 2 ? 2 : 1) << r.err;
  EXPECT_NE(r.err.substr(0, r.err.find('\n')).find(path), std::string::npos) << r.err;
}

}  // namespace

TEST(BadPaths, EverySubcommandNamesTheBadPathInOneLine) {
  zoo::test::TempDir dir;
  const std::string model = kSource + "/configs/models/cv.toml";
  const std::string data = kSource + "/configs/datasets/ngsim-us101-sample.toml";
  const std::string experiment = kSource + "/configs/experiments/quick.toml";
  dir.write("afile", "a file where a folder should be");
  const std::string folder = dir.path.string();
  std::vector<BadPath> bad = {{"missing", (dir.path / "missing.toml").string()},
                              {"a folder", folder},
                              {"under a file", (dir.path / "afile/x.toml").string()}};
  if (::geteuid() != 0) {  // root reads every file whatever its mode
    const auto locked = dir.write("locked.toml", "[model]\nname = 'cv'\n");
    ::chmod(locked.c_str(), 0);
    bad.push_back({"unreadable", locked.string()});
  }
  for (const BadPath& b : bad) {
    SCOPED_TRACE(b.what);
    const std::string& p = b.path;
    for (const std::string& args :
         {"config check " + p, "data stats " + p, "train " + p + " --data " + data,
          "train " + model + " --data " + p, "eval " + p + " --data " + data,
          "eval " + model + " --data " + p, "run " + p, "bench " + p, "check " + p, "demo " + p})
      expect_one_line_naming(args, p);
    if (b.what != "missing") {  // an output folder that cannot be one
      const std::string out = b.what == "a folder" ? (dir.path / "afile").string() : p;
      expect_one_line_naming("run " + experiment + " --out " + out, "afile");
      expect_one_line_naming("data simulate --minutes 0.5 --out " + out, "afile");
    }
    if (b.what != "unreadable") expect_one_line_naming("report " + p, p);
  }
  const std::string trained = kSource + "/configs/models/vlstm.toml";
  for (const BadPath& b : bad)
    expect_one_line_naming("eval " + trained + " --data " + data + " --checkpoint " + b.path,
                           b.path);
}
