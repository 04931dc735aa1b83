// zoo check (eval/testing/.../conformance.h): the flawed fixture plugin breaks one
// property per flaw and the check's line for it fails with exit 1; a
// declared exception is reported, not failed; real windows; bad input.
// Every shipped model's own check is a ctest of its own (check.NAME).
#include <gtest/gtest.h>

#include <map>
#include <sstream>

#include "cli_runner.h"
#include "test_util.h"

using zoo::test::Result;
using zoo::test::run_zoo;
using zoo::test::TempDir;

namespace {

const std::string kSource = ZOO_TEST_SOURCE_DIR;
const std::string kFlawed = " --plugin-dir " ZOO_TEST_FIXTURES "/fixture_flawed --threads 1";

// The status word of each property line ("pass", "FAIL", "exception").
std::map<std::string, std::string> statuses(const std::string& out) {
  std::map<std::string, std::string> s;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("  ", 0) != 0) continue;
    std::istringstream words(line);
    std::string status, name, second;
    words >> status >> name;
    if (name == "masked" || name == "batch" || name == "edge")
      words >> second, name += " " + second;
    s[name] = status;
  }
  return s;
}

std::string flawed_config(const TempDir& dir, const std::string& flaw,
                          const std::string& declared = "") {
  std::string text = "[model]\nname = \"fixture-flawed\"\nflaw = \"" + flaw + "\"\n";
  if (!declared.empty()) text += "declared = \"" + declared + "\"\n";
  return dir.write(flaw + ".toml", text).string();
}

const std::vector<std::string> kProperties = {"causality",   "masked slots", "batch size",
                                              "determinism", "save/load",    "edge scenes",
                                              "gradients",   "prediction"};

}  // namespace

TEST(Check, TheFixtureWithoutAFlawPassesEveryProperty) {
  TempDir dir;
  Result r = run_zoo("check " + flawed_config(dir, "none") + kFlawed);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  auto s = statuses(r.out);
  for (const std::string& p : kProperties)
    EXPECT_EQ(s[p], "pass") << p << "\n" << r.out;
  EXPECT_NE(r.out.find("fixture-flawed: 8 of 8 properties passed"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("64 hand-built highway windows, T 30, F 50"), std::string::npos) << r.out;
}

TEST(Check, EachFlawFailsItsOwnProperty) {
  const std::map<std::string, std::string> broken = {
      {"future", "causality"}, {"masked", "masked slots"}, {"batch", "batch size"},
      {"seed", "determinism"}, {"save", "save/load"},      {"edge", "edge scenes"},
      {"dead", "gradients"},   {"shape", "prediction"}};
  TempDir dir;
  for (const auto& [flaw, property] : broken) {
    Result r = run_zoo("check " + flawed_config(dir, flaw) + kFlawed);
    EXPECT_EQ(r.code, 1) << flaw << "\n" << r.out << r.err;
    auto s = statuses(r.out);
    for (const std::string& p : kProperties)
      EXPECT_EQ(s[p], p == property ? "FAIL" : "pass") << flaw << ": " << p << "\n" << r.out;
  }
  // A prediction that changes from call to call breaks every comparison.
  Result r = run_zoo("check " + flawed_config(dir, "unseeded") + kFlawed);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(statuses(r.out)["determinism"], "FAIL") << r.out;
  EXPECT_EQ(statuses(r.out)["causality"], "FAIL") << r.out;
}

TEST(Check, TheLeakingModelsCausalityLineNamesTheChange) {
  TempDir dir;
  Result r = run_zoo("check " + flawed_config(dir, "future") + kFlawed);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("FAIL       causality     future, future_mask and maneuver replaced by "
                       "noise: predictions changed by"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("7 of 8 properties passed"), std::string::npos) << r.out;
}

TEST(Check, ADeclaredExceptionIsReportedWithItsReason) {
  TempDir dir;
  Result r = run_zoo("check " + flawed_config(dir, "future", "causality") + kFlawed);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(statuses(r.out)["causality"], "exception") << r.out;
  EXPECT_NE(r.out.find("[declared exception: a test fixture that breaks it on purpose]"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("7 of 8 properties passed, 1 declared exceptions"), std::string::npos);
  // Declared but not needed: still a pass, and said so.
  Result clean = run_zoo("check " + flawed_config(dir, "none", "causality") + kFlawed);
  EXPECT_EQ(clean.code, 0);
  EXPECT_NE(clean.out.find("declared exception, not needed"), std::string::npos) << clean.out;
  // A property the check does not have.
  Result typo = run_zoo("check " + flawed_config(dir, "none", "causalty") + kFlawed);
  EXPECT_EQ(typo.code, 1);
  EXPECT_EQ(statuses(typo.out)["causalty"], "FAIL") << typo.out;
}

TEST(Check, RealWindowsFromADataset) {
  Result r = run_zoo("check " + kSource + "/configs/models/cv.toml --data " + kSource +
                     "/configs/datasets/ngsim-us101-sample.toml --threads 1");
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("64 test windows of ngsim-us101-sample, T 30, F 50"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("gradients     no parameters to train"), std::string::npos) << r.out;
}

TEST(Check, BadInputIsOneLine) {
  TempDir dir;
  const std::string cfg = flawed_config(dir, "none");
  Result missing =
      run_zoo("check " + cfg + kFlawed + " --checkpoint " + (dir.path / "nope.pt").string());
  EXPECT_EQ(missing.code, 1);
  EXPECT_EQ(missing.err_lines(), 1) << missing.err;
  EXPECT_NE(missing.err.find("nope.pt: checkpoint not found"), std::string::npos) << missing.err;
  Result key = run_zoo("check " + cfg + kFlawed + " --set model.flav=1");
  EXPECT_EQ(key.code, 1);
  EXPECT_EQ(key.err_lines(), 1) << key.err;
  EXPECT_NE(key.err.find("model.flav"), std::string::npos) << key.err;
  Result flaw = run_zoo("check " + cfg + kFlawed + " --set model.flaw=nan");
  EXPECT_EQ(flaw.code, 1);
  EXPECT_EQ(flaw.err_lines(), 1) << flaw.err;
  EXPECT_EQ(run_zoo("check " + cfg + kFlawed + " --history 1").code, 2);
  EXPECT_EQ(run_zoo("check").code, 2);
}

TEST(Check, EveryLaneModelRefusesEthUcyInOneLine) {
  const std::map<std::string, std::string> needs = {
      {"pip", "needs the nine lane-relative slots"},
      {"stdan", "needs the nine lane-relative slots"},
      {"wsip", "needs the nine lane-relative slots"},
      {"gava", "needs the nine lane-relative slots"},
      {"cslstm", "needs the nine lane-relative slots"},
      {"gameformer", "reads road context (batch.lanes), which this dataset does not provide"},
      {"multipath", "reads road context (batch.lanes), which this dataset does not provide"}};
  for (const auto& [model, what] : needs) {
    Result r =
        run_zoo("check " + kSource + "/configs/models/" + model + ".toml --profile quick " +
                "--threads 1 --quiet --data " + kSource + "/configs/datasets/ethucy-eth.toml");
    EXPECT_EQ(r.code, 1) << model << ": " << r.out << r.err;
    EXPECT_EQ(r.err_lines(), 1) << model << ": " << r.err;
    EXPECT_NE(r.err.find(model + ": " + what), std::string::npos) << r.err;
  }
}

TEST(Check, PedestrianScenesHaveTheirShapeAndLayout) {
  Result r = run_zoo("check " + kSource + "/configs/models/cv.toml --threads 1 --layout nearest");
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("64 hand-built pedestrian windows, T 8, F 12 at 2.5 Hz, nearest 12 agents, "
                       "world frame"),
            std::string::npos)
      << r.out;
  Result bad = run_zoo("check " + kSource + "/configs/models/cv.toml --layout grid");
  EXPECT_EQ(bad.code, 2) << bad.err;
  EXPECT_NE(bad.err.find("--layout: expected all, lanes or nearest, got 'grid'"), std::string::npos)
      << bad.err;
  Result agents = run_zoo("check " + kSource + "/configs/models/cv.toml --agents 5 --layout lanes");
  EXPECT_EQ(agents.code, 2) << agents.err;
}
