// zoo train / zoo run / zoo eval --nproc N and ranks started by a
// launcher's variables (issue 21), on real processes over loopback: the
// ranks' run ends where one process's does (within float rounding: 4
// steps), sharded evaluation gives one process's scores exactly, a killed
// rank stops the others with a line naming it and the same command
// resumes, a rank that cannot reach the master fails in one line, and bad
// --nproc / ZOO_DIST_TIMEOUT values are one line.
#include <gtest/gtest.h>

#include <chrono>
#include <regex>

#include <zoo/json.h>
#include <zoo/trainer.h>

#include "cli_runner.h"
#include "free_port.h"
#include "tiny_experiment.h"

namespace fs = std::filesystem;
using zoo::test::slurp;
using zoo::test::Tiny;

namespace {

// The train total of each epoch in a train.log.
std::vector<double> epoch_losses(const fs::path& log) {
  std::vector<double> out;
  const std::string text = slurp(log);
  std::regex line(R"(epoch \d+ lr=\S+ train [^|]*total=([0-9.eE+-]+))");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), line); it != std::sregex_iterator();
       ++it)
    out.push_back(std::stod((*it)[1]));
  return out;
}

std::string train_args(const Tiny& t, const fs::path& out) {
  return "train " + t.vlstm.string() + " --data " + t.dataset.string() + " --out " + out.string();
}

}  // namespace

TEST(DataParallel, TwoRanksEndWhereOneProcessEnds) {
  Tiny t;
  t.dir.write("dp-vlstm.toml", "extends = \"tiny-vlstm.toml\"\n[train]\nepochs = 2\n");
  t.vlstm = t.dir.path / "dp-vlstm.toml";
  const fs::path one = t.dir.path / "one", two = t.dir.path / "two";
  auto a = t.zoo(train_args(t, one));
  ASSERT_EQ(a.code, 0) << a.err;
  auto b = t.zoo(train_args(t, two) + " --nproc 2");
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_NE(slurp(two / "train.log").find(", 2 data-parallel ranks"), std::string::npos);
  const auto la = epoch_losses(one / "train.log"), lb = epoch_losses(two / "train.log");
  ASSERT_EQ(la.size(), 2u);
  ASSERT_EQ(lb.size(), 2u);
  for (std::size_t e = 0; e < 2; ++e)  // 8 steps: the sums in another order, nothing more
    EXPECT_NEAR(lb[e], la[e], 1e-4 * la[e]) << "epoch " << e + 1;
  EXPECT_TRUE(fs::exists(two / "config.toml"));  // written once, by rank 0
  EXPECT_EQ(zoo::Trainer::inspect(two / "checkpoint" / "last.pt").epochs, 2);
}

TEST(DataParallel, AnExperimentRunsWithTwoRanks) {
  Tiny t;
  auto one = t.zoo("run " + t.experiment.string() + " --out " + (t.dir.path / "a" / "x").string());
  ASSERT_EQ(one.code, 0) << one.err;
  auto two = t.zoo("run " + t.experiment.string() + " --out " + (t.dir.path / "b" / "x").string() +
                   " --nproc 2");
  ASSERT_EQ(two.code, 0) << two.err;
  EXPECT_NE(two.out.find("vlstm"), std::string::npos) << two.out;  // the report, once
  const std::string ra = slurp(t.dir.path / "a" / "x" / "results.csv");
  const std::string rb = slurp(t.dir.path / "b" / "x" / "results.csv");
  ASSERT_FALSE(rb.empty());
  // The same rows; CV's numbers identical (not trained), V-LSTM's within rounding.
  std::regex cells(R"(rmse,point,50,([0-9.eE+-]+),([0-9.eE+-]+))");
  std::smatch ma, mb;
  ASSERT_TRUE(std::regex_search(ra, ma, cells));
  ASSERT_TRUE(std::regex_search(rb, mb, cells));
  EXPECT_EQ(ma[1], mb[1]);
  EXPECT_NEAR(std::stod(mb[2]), std::stod(ma[2]), 1e-3 * std::stod(ma[2]));
}

// zoo eval --nproc N: the ranks share the batches and rank 0 scores them
// in order, so the scores are one process's to the last digit, for a
// sampling model too (RHINO: its draws are seeded per batch). 5 batches:
// 2 and 3 ranks both end with an uneven round.
TEST(DataParallel, ShardedEvaluationGivesOneProcesssScores) {
  Tiny t;
  t.write_stage_models();
  const fs::path experiment = t.write_stage_experiment();
  const fs::path out = t.dir.path / "runs";
  auto trained = t.zoo("run " + experiment.string() + " --out " + out.string());
  ASSERT_EQ(trained.code, 0) << trained.err;
  const fs::path config = out / "rhino" / "config.toml";
  const std::string eval = "eval " + config.string() + " --data " + config.string() +
                           " --checkpoint " + (out / "rhino" / "checkpoint" / "best.pt").string() +
                           " --set eval.batch_size=8 --json";
  auto one = t.zoo(eval);
  ASSERT_EQ(one.code, 0) << one.err;
  ASSERT_NE(one.out.find("\"best_of_k\""), std::string::npos) << one.out;
  // 40 windows in batches of 8: 5 batches, so both world sizes end with an
  // uneven round. (Rank 0 scoring everything alone would pass the equality
  // below too; the per-batch seeding is what makes it hold when ranks 1 and
  // 2 draw: with one seed for the split it fails, checked by hand.)
  ASSERT_EQ(zoo::parse_json(one.out, "eval").at("windows", "eval").number, 40);
  for (int n : {2, 3}) {
    auto ranks = t.zoo(eval + " --nproc " + std::to_string(n));
    ASSERT_EQ(ranks.code, 0) << ranks.err;
    EXPECT_EQ(ranks.out, one.out) << n << " ranks";  // printed once, by rank 0
  }
  // The same seed gives the same draws; another seed, others.
  auto again = t.zoo(eval);
  EXPECT_EQ(again.out, one.out);
  auto other = t.zoo(eval + " --seed 7");
  ASSERT_EQ(other.code, 0) << other.err;
  EXPECT_NE(other.out, one.out);
}

TEST(DataParallel, AKilledRankStopsTheOthersAndTheSameCommandResumes) {
  Tiny t;
  t.dir.write("dp-vlstm.toml", "extends = \"tiny-vlstm.toml\"\n[train]\nepochs = 3\n");
  t.vlstm = t.dir.path / "dp-vlstm.toml";
  const fs::path out = t.dir.path / "k";
  // 4 batches an epoch: rank 1 dies at epoch 2's second batch.
  auto killed = zoo::test::run_zoo(train_args(t, out) + " --nproc 2 --threads 1 --quiet",
                                   t.env + " ZOO_CRASH_AT=train-batch:6 ZOO_CRASH_RANK=1");
  EXPECT_EQ(killed.code, 1);
  EXPECT_NE(killed.err.find("rank 1 (signal 9)"), std::string::npos) << killed.err;
  EXPECT_NE(killed.err.find("rank 0 of 2: lost the other ranks"), std::string::npos) << killed.err;
  EXPECT_EQ(zoo::Trainer::inspect(out / "checkpoint" / "last.pt").epochs, 1);
  auto resumed = t.zoo(train_args(t, out) + " --nproc 2");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_EQ(zoo::Trainer::inspect(out / "checkpoint" / "last.pt").epochs, 3);
  const std::string log = slurp(out / "train.log");
  EXPECT_EQ(epoch_losses(out / "train.log").size(), 3u) << log;  // epoch 1 was not run again
}

TEST(DataParallel, ARankThatCannotReachTheMasterFailsInOneLine) {
  Tiny t;
  const auto start = std::chrono::steady_clock::now();
  auto r = zoo::test::run_zoo(
      train_args(t, t.dir.path / "u") + " --threads 1",
      t.env + " WORLD_SIZE=2 RANK=1 MASTER_ADDR=127.0.0.1 ZOO_DIST_TIMEOUT=2 MASTER_PORT=" +
          std::to_string(zoo::test::free_port()));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("rank 1 of 2: cannot join the process group at 127.0.0.1:"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err_lines(), 1) << r.err;
  EXPECT_LT(seconds, 30.0);
}

TEST(DataParallel, BadNprocAndTimeoutAreOneLine) {
  Tiny t;
  auto zero = t.zoo(train_args(t, t.dir.path / "z") + " --nproc 0");
  EXPECT_EQ(zero.code, 2);
  EXPECT_NE(zero.err.find("--nproc: expected 1 or more, got 0"), std::string::npos) << zero.err;
  auto both = t.zoo("run " + t.experiment.string() + " --nproc 2 --jobs 2");
  EXPECT_EQ(both.code, 2);
  EXPECT_NE(both.err.find("--jobs and --nproc: one or the other"), std::string::npos) << both.err;
  auto nested = zoo::test::run_zoo(train_args(t, t.dir.path / "n") + " --nproc 2",
                                   t.env + " WORLD_SIZE=2 RANK=0");
  EXPECT_EQ(nested.code, 2);
  EXPECT_NE(nested.err.find("already one rank of several"), std::string::npos) << nested.err;
  // zoo eval --nproc checks its inputs before starting ranks: one message.
  auto eval = t.zoo("eval " + t.vlstm.string() + " --data " + t.dataset.string() + " --nproc 2");
  EXPECT_EQ(eval.code, 2);
  const std::string required = "--checkpoint FILE is required";
  const auto first = eval.err.find(required);
  ASSERT_NE(first, std::string::npos) << eval.err;
  EXPECT_EQ(eval.err.find(required, first + 1), std::string::npos) << eval.err;
  auto timeout = zoo::test::run_zoo(train_args(t, t.dir.path / "t"),
                                    t.env + " WORLD_SIZE=2 RANK=0 ZOO_DIST_TIMEOUT=soon");
  EXPECT_EQ(timeout.code, 1);
  EXPECT_NE(timeout.err.find("ZOO_DIST_TIMEOUT: expected seconds"), std::string::npos)
      << timeout.err;
  EXPECT_EQ(timeout.err_lines(), 1);
}
