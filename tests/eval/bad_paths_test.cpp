// Every subcommand given a path that is missing, a folder where a file
// belongs, a file where a folder belongs, or unreadable (issue 20): exit 1
// with one line naming the path (2 with the usage line for a usage error),
// never a crash or another exit code.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <thread>
#include <vector>

#include "cli_runner.h"
#include "test_util.h"
#include "tiny_experiment.h"

namespace {

const std::string kSource = ZOO_TEST_SOURCE_DIR;

struct BadPath {
  std::string what, path;
};

struct Call {
  std::string args, named;
};

// Runs every call, two at a time (each pays LibTorch's start-up), and
// checks each failed with one line naming what it should.
void expect_one_line_naming(const std::vector<Call>& calls, const std::string& env = "") {
  std::vector<zoo::test::Result> results(calls.size());
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i = next++; i < calls.size(); i = next++)
      results[i] = zoo::test::run_zoo(calls[i].args + " --threads 1 --quiet", env);
  };
  std::thread other(work);
  work();
  other.join();
  for (std::size_t i = 0; i < calls.size(); ++i) {
    const zoo::test::Result& r = results[i];
    SCOPED_TRACE("zoo " + calls[i].args);
    EXPECT_TRUE(r.code == 1 || r.code == 2) << r.code << " " << r.err;
    EXPECT_EQ(r.err_lines(), r.code == 2 ? 2 : 1) << r.err;
    EXPECT_NE(r.err.substr(0, r.err.find('\n')).find(calls[i].named), std::string::npos) << r.err;
  }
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
  std::vector<Call> calls;
  for (const BadPath& b : bad) {
    const std::string& p = b.path;
    for (const std::string& args :
         {"config check " + p, "data stats " + p, "train " + p + " --data " + data,
          "train " + model + " --data " + p, "eval " + p + " --data " + data,
          "eval " + model + " --data " + p, "run " + p, "bench " + p, "check " + p, "demo " + p})
      calls.push_back({args, p});
    if (b.what != "missing") {  // an output folder that cannot be one
      const std::string out = b.what == "a folder" ? (dir.path / "afile").string() : p;
      calls.push_back({"run " + experiment + " --out " + out, "afile"});
      calls.push_back({"data simulate --minutes 0.5 --out " + out, "afile"});
    }
    if (b.what != "unreadable") calls.push_back({"report " + p, p});
  }
  const std::string trained = kSource + "/configs/models/vlstm.toml";
  for (const BadPath& b : bad)
    calls.push_back({"eval " + trained + " --data " + data + " --checkpoint " + b.path, b.path});
  expect_one_line_naming(calls);
}

// --set with values of every kind a user gets wrong: malformed TOML, a
// table nobody reads, numbers too large for TOML, NaN, infinities and
// negative values where a count or a rate belongs. One line naming --set
// or the key, exit 1 (2 for a usage error), never a crash.
TEST(BadSet, EveryKindOfBadOverrideIsOneLine) {
  zoo::test::Tiny t;
  // zoo train reads every key (model, train, eval, dataset) before it
  // trains; were one accepted, the tiny model would train for a second.
  const std::string train = "train " + t.vlstm.string() + " --data " + t.dataset.string() +
                            " --out " + (t.dir.path / "out").string();
  struct Override {
    std::string assignment, named;
  };
  const std::vector<Override> bad = {
      {"model.embedding=[1,", "--set"},
      {"model.embedding", "--set"},
      {"=3", "--set"},
      {"model.nosuch.table.key=1", "model.nosuch"},
      {"nosuch.key=1", "nosuch"},
      {"model.embedding=99999999999999999999", "--set"},
      {"model.embedding=-4", "model.embedding"},
      {"model.embedding=0", "model.embedding"},
      {"model.embedding=2.5", "model.embedding"},
      {"model.position_scale=nan", "model.position_scale"},
      {"model.position_scale=-inf", "model.position_scale"},
      {"model.position_scale=1e400", "--set"},
      {"model.output='laplace'", "model.output"},
      {"train.lr=-0.1", "train.lr"},
      {"train.lr=nan", "train.lr"},
      {"train.epochs=-1", "train.epochs"},
      {"train.batch_size=0", "train.batch_size"},
      {"eval.horizons=[1, -2]", "eval.horizons"},
      {"eval.precision='fp8'", "eval.precision"},
      {"eval.best_of='all'", "eval.best_of"},
      {"eval.min_ade_at='fde'", "eval.min_ade_at"},
      {"dataset.windows.layout='grid'", "dataset.windows.layout"},
      {"dataset.windows.agents=40", "dataset.windows.agents"},
      {"dataset.windows.protocol='sgn'", "dataset.windows.protocol"},
      {"dataset.windows.frame='image'", "dataset.windows.frame"},
      {"dataset.windows.maneuver='heading'", "dataset.windows.maneuver"},
      {"dataset.windows.turn_degrees=-5.0", "dataset.windows.turn_degrees"},
      {"dataset.windows.radius=0.0", "dataset.windows.radius"},
      {"dataset.windows.history=-3", "dataset.windows.history"},
      {"dataset.split.test_fraction=1.5", "dataset.split.test_fraction"},
      {"model.embedding=1000000000000",
       "model.embedding: expected an integer from 1 to 4096"},  // before any allocation
  };
  std::vector<Call> calls;
  for (const Override& o : bad)
    calls.push_back({train + " --set \"" + o.assignment + "\"", o.named});
  expect_one_line_naming(calls, t.env);
}
