// [experiment.run_overrides]: merged over every run's model config before
// the run's own overrides (eval/experiment/experiment.cpp), and its bad keys.
#include <gtest/gtest.h>

#include <filesystem>

#include "cli_runner.h"
#include "test_util.h"
#include "tiny_experiment.h"

namespace fs = std::filesystem;
using zoo::test::kSource;
using zoo::test::slurp;

namespace {

fs::path experiment(const zoo::test::Tiny& t, const std::string& extra) {
  return t.dir.write("over.toml",
                     "[experiment]\nname = \"over\"\ndataset = \"tiny-data.toml\"\n"
                     "runs = [\"cv\", \"vlstm\", \"v2\"]\n" +
                         extra + "\n[runs.cv]\nmodel = \"" + kSource +
                         "/configs/models/cv.toml\"\n[runs.vlstm]\nmodel = "
                         "\"tiny-vlstm.toml\"\n[runs.v2]\nmodel = \"tiny-vlstm.toml\"\n"
                         "[runs.v2.overrides.train]\nmax_windows = 48\n");
}

}  // namespace

TEST(RunOverrides, EveryRunGetsThemAndItsOwnOverridesWin) {
  zoo::test::Tiny t;
  const fs::path out = t.dir.path / "runs";
  auto r =
      t.zoo("run " + experiment(t, "[experiment.run_overrides.train]\nmax_windows = 32").string() +
            " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  // tiny-vlstm.toml says 128; the experiment 32; v2's own table 48.
  EXPECT_NE(slurp(out / "vlstm/train.log").find(": 32 train /"), std::string::npos)
      << slurp(out / "vlstm/train.log");
  EXPECT_NE(slurp(out / "v2/train.log").find(": 48 train /"), std::string::npos)
      << slurp(out / "v2/train.log");
}

TEST(RunOverrides, BadOnesAreOneLineNamingTheKey) {
  zoo::test::Tiny t;
  auto misspelt =
      t.zoo("run " + experiment(t, "[experiment.run_overrides.train]\nepocs = 1").string() +
            " --out " + (t.dir.path / "a").string());
  EXPECT_NE(misspelt.code, 0);
  EXPECT_NE(misspelt.err.find("train.epocs: [train] has no key 'epocs' (did you mean 'epochs'?"),
            std::string::npos)
      << misspelt.err;
  auto scalar = t.zoo("run " + experiment(t, "run_overrides = 3").string() + " --out " +
                      (t.dir.path / "b").string());
  EXPECT_NE(scalar.code, 0);
  EXPECT_NE(scalar.err.find("experiment.run_overrides: expected a table"), std::string::npos)
      << scalar.err;
}
