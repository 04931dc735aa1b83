// zoo run --jobs N and --only RUN end to end (eval/pipeline/parallel_runs.cpp):
// the numbers of one process, runs after their stage, failures named, and
// Ctrl-C passed on to every child.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include "cli_runner.h"
#include "test_util.h"
#include "tiny_experiment.h"

namespace fs = std::filesystem;
using zoo::test::kSource;
using zoo::test::Result;
using zoo::test::slurp;
using zoo::test::Tiny;

// --jobs N: the runs as child processes, a run after its stage_run; the
// same numbers as one process (each run gets the same thread count), a
// second run trains nothing, and a run that fails is named in one line.
TEST(ParallelRuns, GiveTheNumbersOfSerialRuns) {
  Tiny t;
  t.write_stage_models();
  const fs::path experiment = t.dir.write("parallel.toml", R"([experiment]
name = "parallel"
dataset = "tiny-data.toml"
seeds = [0, 1]
runs = ["cv", "giraffe", "rhino"]
[runs.cv]
model = ")" + kSource + R"(/configs/models/cv.toml"
[runs.giraffe]
model = "tiny-giraffe.toml"
[runs.rhino]
model = "tiny-rhino.toml"
stage_run = "giraffe"
)");
  // (Not siblings: the parallel runs must train, not copy the serial checkpoints.)
  const fs::path serial = t.dir.path / "serial", parallel = t.dir.path / "p" / "parallel";
  Result s = t.zoo("run " + experiment.string() + " --out " + serial.string());
  ASSERT_EQ(s.code, 0) << s.err;
  Result p = t.zoo("run " + experiment.string() + " --out " + parallel.string() + " --jobs 3");
  ASSERT_EQ(p.code, 0) << p.err;
  EXPECT_NE(p.out.find("## Wall time"), std::string::npos);
  EXPECT_EQ(zoo::test::without_wall_time(p.out),
            zoo::test::without_wall_time(s.out));  // the report
  for (const char* run :
       {"cv-seed0", "cv-seed1", "giraffe-seed0", "giraffe-seed1", "rhino-seed0", "rhino-seed1"}) {
    EXPECT_EQ(slurp(parallel / run / "metrics.json"), slurp(serial / run / "metrics.json")) << run;
    EXPECT_TRUE(fs::exists(parallel / run / "run.log")) << run;
  }
  EXPECT_NE(slurp(parallel / "rhino-seed1/train.log").find("epoch 1 "), std::string::npos);
  EXPECT_EQ(slurp(parallel / "results.csv"), slurp(serial / "results.csv"));
  EXPECT_NE(slurp(parallel / "rhino-seed1/config.toml")
                .find((parallel / "giraffe-seed1/checkpoint/best.pt").string()),
            std::string::npos);

  // Again: every checkpoint is complete, nothing trains.
  const std::string log = slurp(parallel / "giraffe-seed0/train.log");
  ASSERT_EQ(t.zoo("run " + experiment.string() + " --out " + parallel.string() + " --jobs 2").code,
            0);
  EXPECT_EQ(slurp(parallel / "giraffe-seed0/train.log"), log);

  // A run that fails (its metrics.json cannot be written) is named, with its log.
  const fs::path broken = t.dir.path / "broken";
  fs::create_directories(broken / "cv-seed1/metrics.json");
  Result b = t.zoo("run " + experiment.string() + " --out " + broken.string() + " --jobs 2");
  EXPECT_EQ(b.code, 1);
  EXPECT_EQ(b.err_lines(), 1) << b.err;
  EXPECT_NE(b.err.find("run cv-seed1 failed (exit 1): "), std::string::npos) << b.err;
  EXPECT_NE(b.err.find("metrics.json"), std::string::npos) << b.err;
  EXPECT_NE(b.err.find("(log " + (broken / "cv-seed1/run.log").string() + ")"), std::string::npos)
      << b.err;
  EXPECT_FALSE(fs::exists(broken / "report.md"));

  // --only: one run of the experiment; its stage must be trained already.
  const fs::path alone = t.dir.path / "alone";
  Result early =
      t.zoo("run " + experiment.string() + " --out " + alone.string() + " --only rhino-seed0");
  EXPECT_EQ(early.code, 1);
  EXPECT_EQ(early.err_lines(), 1) << early.err;
  EXPECT_NE(early.err.find("run rhino-seed0: its stage_run 'giraffe-seed0' is not trained yet"),
            std::string::npos)
      << early.err;
  Result cv = t.zoo("run " + experiment.string() + " --out " + alone.string() + " --only cv-seed1");
  ASSERT_EQ(cv.code, 0) << cv.err;
  EXPECT_EQ(slurp(alone / "cv-seed1/metrics.json"), slurp(serial / "cv-seed1/metrics.json"));
  EXPECT_FALSE(fs::exists(alone / "report.md"));
  EXPECT_FALSE(fs::exists(alone / "cv-seed0"));
  Result unknown = t.zoo("run " + experiment.string() + " --out " + alone.string() + " --only cv");
  EXPECT_EQ(unknown.code, 2);
  EXPECT_NE(unknown.err.find("--only: expected one of the experiment's runs (cv-seed0, cv-seed1, "
                             "giraffe-seed0, giraffe-seed1, rhino-seed0, rhino-seed1), got 'cv'"),
            std::string::npos)
      << unknown.err;
  EXPECT_EQ(t.zoo("run " + experiment.string() + " --jobs 0").code, 2);
}

// Ctrl-C during zoo run --jobs: every child saves its checkpoint, the
// parent says how to go on, and the same command finishes with exactly the
// numbers of an uninterrupted run.
TEST(ParallelRuns, StopOnCtrlCAndResume) {
  Tiny t;
  t.dir.write("long-vlstm.toml", R"(extends = "tiny-vlstm.toml"
[train]
epochs = 25
)");
  const fs::path experiment = t.dir.write("long.toml", R"([experiment]
name = "long"
dataset = "tiny-data.toml"
runs = ["a", "b"]
[runs.a]
model = "long-vlstm.toml"
[runs.b]
model = "long-vlstm.toml"
[runs.b.overrides.model]
embedding = 6
)");
  const fs::path out = t.dir.path / "p" / "long", reference = t.dir.path / "reference";
  const std::string run = "run " + experiment.string() + " --out " + out.string() + " --jobs 2";
  const fs::path err = t.dir.path / "interrupted.err";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string cmd = "exec env " + t.env + " " + ZOO_BINARY + " " + run +
                            " --threads 1 --quiet 2> " + err.string() + " < /dev/null";
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Wait until both runs are a few epochs in, then Ctrl-C the parent.
  bool started = false;
  for (int i = 0; i < 600 && !started; ++i) {
    ::usleep(100 * 1000);
    started = slurp(out / "a/train.log").find("epoch 2 ") != std::string::npos &&
              slurp(out / "b/train.log").find("epoch 2 ") != std::string::npos;
  }
  ASSERT_TRUE(started) << slurp(err);
  ::kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_NE(slurp(err).find("interrupted: the runs saved their checkpoints; run the same command "
                            "again to continue"),
            std::string::npos)
      << slurp(err);
  for (const char* r : {"a", "b"}) {
    EXPECT_TRUE(fs::exists(out / r / "checkpoint/last.pt")) << r;
    EXPECT_EQ(slurp(out / r / "train.log").find("epoch 25 "), std::string::npos) << r;
    EXPECT_FALSE(fs::exists(out / r / "metrics.json")) << r;
  }
  EXPECT_FALSE(fs::exists(out / "report.md"));

  Result resumed = t.zoo(run);
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  ASSERT_EQ(t.zoo("run " + experiment.string() + " --out " + reference.string()).code, 0);
  for (const char* r : {"a", "b"})
    EXPECT_EQ(slurp(out / r / "metrics.json"), slurp(reference / r / "metrics.json")) << r;
}
