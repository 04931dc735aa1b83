// Crash safety, shown on real processes (issue 20): zoo train and zoo run
// --jobs killed with SIGKILL at chosen points (zoo/runtime.h crash_point:
// during an epoch, during validation, half-way through writing a
// checkpoint or metrics.json) and at random times; a file size limit as a
// full disk; damaged checkpoints and metrics.json. After each, the same
// command ends with the metrics of an uninterrupted run, and no file is
// ever found half-written.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <random>
#include <thread>
#include <vector>

#include <zoo/trainer.h>

#include "cli_runner.h"
#include "tiny_experiment.h"

namespace fs = std::filesystem;
using zoo::test::Result;
using zoo::test::slurp;
using zoo::test::Tiny;

namespace {

constexpr int kKilled = 128 + SIGKILL;  // what sh reports for a command killed by SIGKILL

// A V-LSTM of 3 epochs (about 0.1 s each) of 4 batches on the tiny dataset, and the command
// that trains and evaluates it into `out` (zoo run of a one-run
// experiment: out/v/checkpoint, out/v/metrics.json, the report). Each
// output folder gets a parent of its own: zoo run adopts a trained
// checkpoint from a sibling experiment, which would skip the training.
struct Training {
  Tiny t;
  fs::path experiment;
  // `train_tables`: more of the model's [train] (its optimizer, schedule).
  explicit Training(int epochs = 3, const std::string& train_tables = "") {
    t.dir.write("crash-vlstm.toml", "extends = \"tiny-vlstm.toml\"\n[train]\nepochs = " +
                                        std::to_string(epochs) + "\n" + train_tables);
    experiment = t.dir.write("crash-exp.toml", R"([experiment]
name = "crash"
dataset = "tiny-data.toml"
runs = ["v"]
[runs.v]
model = "crash-vlstm.toml"
)");
  }
  fs::path out(const std::string& name) const { return t.dir.path / name / "x"; }
  std::string train(const fs::path& out) const {
    return "run " + experiment.string() + " --out " + out.string();
  }
  Result zoo(const std::string& args, const std::string& env = "") const {
    return zoo::test::run_zoo(args + " --threads 1 --quiet", t.env + " " + env);
  }
  // Starts `zoo ARGS` in the background, output discarded; its pid (the
  // zoo process itself: sh execs it), or -1.
  pid_t start(const std::string& args) const {
    const pid_t pid = ::fork();
    if (pid == 0) {
      const std::string cmd = "exec env " + t.env + " " + ZOO_BINARY + " " + args +
                              " --threads 1 --quiet > /dev/null 2>&1 < /dev/null";
      ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    return pid;
  }
};

// Every checkpoint in `dir` loads, no temporary file is left beside the
// outputs, and metrics.json, when there, is whole.
void expect_nothing_half_written(const fs::path& dir, bool temporaries_allowed = false) {
  if (!fs::exists(dir)) return;  // killed before it wrote anything
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (!temporaries_allowed) {
      EXPECT_EQ(name.find(".tmp"), std::string::npos) << e.path();
    }
    if (name.find(".tmp") != std::string::npos) continue;
    if (e.path().extension() == ".pt") {
      EXPECT_NO_THROW(zoo::Trainer::inspect(e.path())) << e.path();
    }
    if (name == "metrics.json") {
      EXPECT_EQ(slurp(e.path()).find("\"crc32\":\""), slurp(e.path()).rfind("\"crc32\":\""));
      EXPECT_NE(slurp(e.path()).find("\"crc32\":\""), std::string::npos) << e.path();
    }
  }
}

}  // namespace

// Killed at a point of the trainer's or the writer's choosing: the next
// identical command resumes and ends where an uninterrupted run ends.
TEST(Crash, KilledTrainingResumesToTheUninterruptedMetrics) {
  Training x;
  const fs::path reference = x.out("reference");
  Result r = x.zoo(x.train(reference));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string expected = slurp(reference / "v/metrics.json");
  ASSERT_FALSE(expected.empty());
  // 4 batches an epoch, validation after each, last.pt after each epoch,
  // best.pt after each better one, metrics.json at the end.
  int i = 0;
  for (const char* point : {"train-batch:6", "validation-batch:2", "write:last.pt:2",
                            "write:best.pt:1", "write:metrics.json"}) {
    const fs::path out = x.out("killed-" + std::to_string(i++));
    Result killed = x.zoo(x.train(out), std::string("ZOO_CRASH_AT=") + point);
    ASSERT_EQ(killed.code, kKilled) << point << ": " << killed.err;
    EXPECT_FALSE(fs::exists(out / "v/metrics.json")) << point;
    EXPECT_FALSE(fs::exists(out / "report.md")) << point;
    expect_nothing_half_written(out, /*temporaries_allowed=*/true);
    Result resumed = x.zoo(x.train(out));
    ASSERT_EQ(resumed.code, 0) << point << ": " << resumed.err;
    EXPECT_EQ(slurp(out / "v/metrics.json"), expected) << point;
    EXPECT_TRUE(fs::exists(out / "report.md")) << point;
    expect_nothing_half_written(out);  // the killed writer's temporary file is gone too
  }
}

// The same with AdamW and a cosine schedule after a warm-up: their state
// (the optimizer's moments, the rate from the curve) survives a kill. (The
// lr_decay of the vlstm.toml this extends is superseded by the schedule.)
TEST(Crash, KilledAdamwCosineTrainingResumesToTheUninterruptedMetrics) {
  Training x(3,
             "[train.optimizer]\nname = \"adamw\"\n[train.schedule]\nname = "
             "\"cosine\"\nwarmup_epochs = 0.5\n");
  const fs::path reference = x.out("reference");
  Result r = x.zoo(x.train(reference));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string expected = slurp(reference / "v/metrics.json");
  ASSERT_FALSE(expected.empty());
  const fs::path out = x.out("killed");
  ASSERT_EQ(x.zoo(x.train(out), "ZOO_CRASH_AT=train-batch:6").code, kKilled);
  Result resumed = x.zoo(x.train(out));
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_EQ(slurp(out / "v/metrics.json"), expected);
}

// SIGKILL at random times of a run (seeded): whatever it hit, the same
// command finishes with the uninterrupted run's metrics.
TEST(Crash, KilledAtRandomTimesStillEndsTheSame) {
  Training x(30);  // about 4 s of training and evaluation
  const fs::path reference = x.out("reference");
  ASSERT_EQ(x.zoo(x.train(reference)).code, 0);
  const std::string expected = slurp(reference / "v/metrics.json");
  ASSERT_FALSE(expected.empty());
  const fs::path out = x.out("random");
  std::mt19937 random(20);
  int interrupted = 0;
  for (int kill = 0; kill < 3; ++kill) {
    const pid_t pid = x.start(x.train(out));
    ASSERT_GT(pid, 0);
    // Past start-up (about a second of LibTorch), then anywhere in training.
    std::this_thread::sleep_for(std::chrono::milliseconds(900 + random() % 2500));
    ::kill(pid, SIGKILL);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    interrupted += WIFSIGNALED(status) && !fs::exists(out / "v/metrics.json");
    expect_nothing_half_written(out, true);
  }
  EXPECT_GE(interrupted, 1) << "every kill came after the run had ended";
  Result finished = x.zoo(x.train(out));
  ASSERT_EQ(finished.code, 0) << finished.err;
  EXPECT_EQ(slurp(out / "v/metrics.json"), expected);
  expect_nothing_half_written(out);
}

// A file size limit is a full disk: the checkpoint that does not fit is
// one line naming it, exit 1, and the checkpoint before it still loads.
TEST(Crash, FullDiskNamesTheFileAndKeepsThePreviousCheckpoint) {
  Training x;
  const fs::path out = x.out("full");
  ASSERT_EQ(x.zoo(x.train(out), "ZOO_CRASH_AT=train-batch:6").code, kKilled);
  const fs::path last = out / "v/checkpoint/last.pt";
  EXPECT_EQ(zoo::Trainer::inspect(last).epochs, 1);
  const auto size = fs::file_size(last);
  // sh's ulimit -f counts 512-byte blocks; SIGXFSZ ignored, a write past the
  // limit fails with EFBIG as one on a full disk fails with ENOSPC.
  const std::string cmd = "trap '' XFSZ; ulimit -f " + std::to_string(size / 512 / 2) +
                          "; exec env " + x.t.env + " " + ZOO_BINARY + " " + x.train(out) +
                          " --threads 1 --quiet > /dev/null 2> " + (x.t.dir.path / "err").string() +
                          " < /dev/null";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  const std::string err = slurp(x.t.dir.path / "err");
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_NE(err.find((out / "v/checkpoint").string()), std::string::npos) << err;
  EXPECT_NE(err.find("cannot write checkpoint: File too large"), std::string::npos) << err;
  EXPECT_EQ(zoo::Trainer::inspect(last).epochs, 1);
  expect_nothing_half_written(out);
  // With room again, the same command ends the run.
  EXPECT_EQ(x.zoo(x.train(out)).code, 0);
  EXPECT_TRUE(fs::exists(out / "v/metrics.json"));
}

// A cache folder where nothing fits: the run goes on without the cache.
TEST(Crash, FullCacheFolderCostsOnlyTheCache) {
  Training x;
  const std::string cmd = "trap '' XFSZ; ulimit -f 1; exec env " + x.t.env + " " + ZOO_BINARY +
                          " data stats " + x.t.dataset.string() + " --threads 1 > /dev/null 2> " +
                          (x.t.dir.path / "err").string() + " < /dev/null";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << slurp(x.t.dir.path / "err");
  EXPECT_NE(slurp(x.t.dir.path / "err").find("windows not cached (cannot write"), std::string::npos)
      << slurp(x.t.dir.path / "err");
  for (const auto& e : fs::recursive_directory_iterator(x.t.dir.path / "cache"))
    EXPECT_FALSE(e.is_regular_file()) << e.path();
}

// A checkpoint or metrics.json damaged after it was written (one flipped
// bit) is named in one line by the command that reads it.
TEST(Crash, DamagedCheckpointAndMetricsAreNamed) {
  Training x;
  const fs::path out = x.out("damaged");
  ASSERT_EQ(x.zoo(x.train(out), "ZOO_CRASH_AT=train-batch:6").code, kKilled);
  const fs::path last = out / "v/checkpoint/last.pt";
  std::string bytes = zoo::test::read_file(last);
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x04);
  x.t.dir.write(fs::relative(last, x.t.dir.path).string(), bytes);
  Result r = x.zoo(x.train(out));
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err_lines(), 1) << r.err;
  EXPECT_NE(r.err.find(last.string() + ": damaged: its checksum does not match"), std::string::npos)
      << r.err;

  const fs::path runs = x.out("runs");
  ASSERT_EQ(x.zoo("run " + x.t.experiment.string() + " --out " + runs.string()).code, 0);
  std::string metrics = slurp(runs / "vlstm/metrics.json");
  const std::size_t digit = metrics.find_first_of("123456789", metrics.find("\"rmse\""));
  ASSERT_NE(digit, std::string::npos);
  metrics[digit] = metrics[digit] == '9' ? '8' : static_cast<char>(metrics[digit] + 1);
  x.t.dir.write(fs::relative(runs / "vlstm/metrics.json", x.t.dir.path).string(), metrics);
  Result report = x.zoo("report " + runs.string());
  EXPECT_EQ(report.code, 1);
  EXPECT_EQ(report.err_lines(), 1) << report.err;
  EXPECT_NE(report.err.find((runs / "vlstm/metrics.json").string() + ": damaged"),
            std::string::npos)
      << report.err;
}

namespace {

// The pids of the processes whose environment says `parent` started them
// (zoo run --jobs sets ZOO_PARENT_PID in its children's).
std::vector<pid_t> children_of(pid_t parent) {
  std::vector<pid_t> out;
  const std::string mark = "ZOO_PARENT_PID=" + std::to_string(parent);
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string env = zoo::test::read_file(e.path() / "environ");
    for (std::size_t at = 0; at < env.size(); at = env.find('\0', at) + 1) {
      if (env.compare(at, mark.size() + 1, mark + '\0') == 0) out.push_back(std::stoi(name));
      if (env.find('\0', at) == std::string::npos) break;
    }
  }
  return out;
}

}  // namespace

// zoo run --jobs 2: a child killed makes the run fail in one line; the
// parent killed makes its children save and stop (they do not train on
// unseen); either way the same command then finishes with the metrics of
// an uninterrupted run, and runs that had finished are not trained again.
TEST(Crash, KilledParallelRunResumesWithoutRetraining) {
  Training x(40);  // about 4 s a run
  const fs::path experiment = x.t.dir.write("crash-jobs.toml", R"([experiment]
name = "crash-jobs"
dataset = "tiny-data.toml"
runs = ["a", "b"]
[runs.a]
model = "crash-vlstm.toml"
[runs.b]
model = "crash-vlstm.toml"
[runs.b.overrides.model]
embedding = 6
)");
  const fs::path reference = x.out("reference"), out = x.out("jobs");
  auto run = [&](const fs::path& dir) {
    return "run " + experiment.string() + " --out " + dir.string() + " --jobs 2";
  };
  ASSERT_EQ(x.zoo(run(reference)).code, 0);

  // Each child kills itself at its sixth batch.
  Result child = x.zoo(run(out), "ZOO_CRASH_AT=train-batch:6");
  EXPECT_EQ(child.code, 1);
  EXPECT_EQ(child.err_lines(), 1) << child.err;
  EXPECT_NE(child.err.find("failed (signal 9)"), std::string::npos) << child.err;
  expect_nothing_half_written(out, true);

  // The parent killed while both children train: they stop too.
  const pid_t pid = x.start(run(out));
  ASSERT_GT(pid, 0);
  // Both children a few epochs in (they resumed from the first attempt's
  // checkpoints, at epoch 1).
  bool started = false;
  for (int i = 0; i < 600 && !started; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    started = children_of(pid).size() == 2 &&
              slurp(out / "a/train.log").find("epoch 4 ") != std::string::npos &&
              slurp(out / "b/train.log").find("epoch 4 ") != std::string::npos;
  }
  ASSERT_TRUE(started);
  ::kill(pid, SIGKILL);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  // They save and stop within a second or two, long before their 40 epochs.
  for (int i = 0; i < 100 && !children_of(pid).empty(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_TRUE(children_of(pid).empty()) << "children outlived the killed parent";
  for (const char* r : {"a", "b"}) {
    EXPECT_FALSE(fs::exists(out / r / "metrics.json")) << r;
    EXPECT_LT(zoo::Trainer::inspect(out / r / "checkpoint/last.pt").epochs, 40) << r;
  }
  expect_nothing_half_written(out, true);

  Result resumed = x.zoo(run(out));
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  for (const char* r : {"a", "b"})
    EXPECT_EQ(slurp(out / r / "metrics.json"), slurp(reference / r / "metrics.json")) << r;
  // Finished runs are reused, not trained again.
  const auto stamp = fs::last_write_time(out / "a/checkpoint/last.pt");
  Result again = x.zoo(run(out));
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(fs::last_write_time(out / "a/checkpoint/last.pt"), stamp);
  expect_nothing_half_written(out);
}
