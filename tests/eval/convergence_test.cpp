// The convergence rule of the report's training table (report_training.h)
// and the runs' timing.json (run_timing.h).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include <zoo/error.h>

#include "report_training.h"
#include "run_timing.h"
#include "test_util.h"
#include "tiny_experiment.h"

using zoo::cli::recent_fall;

TEST(Convergence, APlateauHasConvergedAndAFallingCurveHasNot) {
  // 30 epochs of 1 / epoch: the last five lower it by 0.0057 of its 0.967 fall.
  std::vector<double> plateau, falling, negative;
  for (int e = 1; e <= 30; ++e) {
    plateau.push_back(1.0 / e);
    falling.push_back(10.0 - 0.3 * e);   // a straight line: 5 of 29 steps of its fall
    negative.push_back(-1.0 - 0.1 * e);  // an NLL below zero, still falling
  }
  ASSERT_TRUE(recent_fall(plateau, 5).has_value());
  EXPECT_LT(*recent_fall(plateau, 5), zoo::cli::kConvergenceFall);
  EXPECT_NEAR(*recent_fall(plateau, 5), (1.0 / 25 - 1.0 / 30) / (1.0 - 1.0 / 30), 1e-12);
  EXPECT_NEAR(*recent_fall(falling, 5), 5.0 / 29.0, 1e-12);
  EXPECT_NEAR(*recent_fall(negative, 5), 5.0 / 29.0, 1e-12);
  // A best epoch before the last five: nothing was gained in them.
  std::vector<double> overfit = plateau;
  for (int i = 0; i < 5; ++i)
    overfit[static_cast<std::size_t>(25 + i)] = 2.0;
  EXPECT_EQ(*recent_fall(overfit, 5), 0.0);
  // Too few epochs or a missing validation: not known.
  EXPECT_FALSE(recent_fall({1.0, 0.5, 0.4}, 5).has_value());
  std::vector<double> gap = plateau;
  gap[3] = std::nan("");
  EXPECT_FALSE(recent_fall(gap, 5).has_value());
}

TEST(Convergence, TimingSumsTheRecordedEpochsAndRefusesADamagedFile) {
  const auto t = zoo::cli::run_timing({2.0, std::nan(""), 3.5}, 1.25, 2);
  EXPECT_EQ(t.epochs, 3);
  EXPECT_EQ(t.unrecorded_epochs, 1);
  EXPECT_DOUBLE_EQ(t.training_seconds, 5.5);
  zoo::test::TempDir dir;
  EXPECT_FALSE(zoo::cli::read_run_timing(dir.path).has_value());
  zoo::cli::write_run_timing(dir.path, t);
  const auto back = zoo::cli::read_run_timing(dir.path);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->threads, 2);
  EXPECT_DOUBLE_EQ(back->evaluation_seconds, 1.25);
  for (const char* bad : {"{\"threads\": 1}", "not json",
                          "{\"threads\": 1, \"epochs\": 1, \"training_seconds\": -1, "
                          "\"unrecorded_epochs\": 0, \"evaluation_seconds\": 0}"}) {
    dir.write("timing.json", bad);
    try {
      zoo::cli::read_run_timing(dir.path);
      ADD_FAILURE() << "read: " << bad;
    } catch (const zoo::Error& e) {
      EXPECT_NE(std::string(e.what()).find("timing.json"), std::string::npos) << e.what();
    }
  }
}

// [train] smoke_test travels into metrics.json and the report's header
// names the run; a run without it is named nowhere, and a report without
// such runs has no such sentence.
TEST(Convergence, ASmokeTestProfileIsNamedInTheReportHeader) {
  zoo::test::Tiny t;
  zoo::test::Result r =
      t.zoo("run " + t.experiment.string() + " --out " + (t.dir.path / "plain").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(zoo::test::slurp(t.dir.path / "plain/report.md").find("Smoke tests"),
            std::string::npos);
  EXPECT_EQ(zoo::test::slurp(t.dir.path / "plain/vlstm/metrics.json").find("smoke_test"),
            std::string::npos);

  r = t.zoo("run " + t.experiment.string() + " --out " + (t.dir.path / "smoke").string() +
            " --set experiment.run_overrides.train.smoke_test=true");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string report = zoo::test::slurp(t.dir.path / "smoke/report.md");
  const std::string header = report.substr(0, report.find("## "));
  EXPECT_NE(header.find("**Smoke tests, not results: `vlstm`.**"), std::string::npos) << header;
  EXPECT_EQ(header.find("`cv`"), std::string::npos) << "CV does not train: " << header;
  EXPECT_NE(zoo::test::slurp(t.dir.path / "smoke/vlstm/metrics.json").find("\"smoke_test\":true"),
            std::string::npos);
  // The label is not a setting: the plain run's checkpoint serves the
  // smoke-test run of the same config (the hash leaves the label out).
  EXPECT_NE(zoo::test::slurp(t.dir.path / "smoke/vlstm/train.log").find("# checkpoint copied from"),
            std::string::npos);

  r = t.zoo("config check " + t.vlstm.string() + " --set train.smoke_test=3");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_EQ(r.err_lines(), 1) << r.err;
  EXPECT_NE(r.err.find("smoke_test"), std::string::npos) << r.err;
}
