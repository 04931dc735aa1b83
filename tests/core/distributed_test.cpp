// Data-parallel training (zoo/distributed.h, Trainer::set_process_group)
// with ranks as threads of this process on a loopback port: the ranks take
// the steps one process takes on the whole batch; the launcher's variables
// are read strictly; a rank that cannot reach the master, or whose peers
// are gone, fails in one line within its timeout.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <chrono>
#include <cstdlib>
#include <thread>

#include <zoo/distributed.h>
#include <zoo/error.h>
#include <zoo/trainer.h>

#include "free_port.h"
#include "test_util.h"
#include "tiny_training.h"

using zoo::test::error_of;

namespace {

zoo::DistributedEnv rank_env(int rank, int world, int port) {
  zoo::DistributedEnv env;
  env.rank = rank, env.world_size = world, env.local_rank = rank, env.master_port = port;
  return env;
}

zoo::TrainOptions options() {
  zoo::TrainOptions o;
  o.epochs = 3;
  o.lr = 0.2;
  o.lr_decay = 0.7;
  o.grad_clip = 0.5;  // clipped on the whole batch's gradient, the same on every rank
  return o;
}

struct Trained {
  std::vector<torch::Tensor> parameters;
  zoo::TrainResult result;
};

// `world` ranks as threads (world 1: one process, no group) on the same
// batches: 6 of 4 windows, the last batch split 2 + 2, 1 + 1 + 2, ...
std::vector<Trained> train(int world, const std::filesystem::path& dir) {
  at::set_num_threads(1);
  std::vector<std::unique_ptr<zoo::test::Source>> train_sets, val_sets;
  for (int r = 0; r < world; ++r) {  // the Source seeds torch: before the threads
    train_sets.push_back(std::make_unique<zoo::test::Source>(6, 3));
    val_sets.push_back(std::make_unique<zoo::test::Source>(3, 4));
  }
  std::vector<Trained> out(static_cast<std::size_t>(world));
  std::vector<std::string> errors(static_cast<std::size_t>(world));
  const int port = zoo::test::free_port();
  auto run = [&](int r) {
    try {
      zoo::test::TinyModel model;
      zoo::Trainer trainer(options(), dir, "h", nullptr, nullptr);
      std::unique_ptr<zoo::ProcessGroup> group;
      if (world > 1) {
        group =
            std::make_unique<zoo::ProcessGroup>(rank_env(r, world, port), std::chrono::seconds(20));
        trainer.set_process_group(group.get());
      }
      auto& o = out[static_cast<std::size_t>(r)];
      o.result = trainer.fit(model, *train_sets[static_cast<std::size_t>(r)],
                             val_sets[static_cast<std::size_t>(r)].get(), false);
      for (const auto& p : model.module()->parameters())
        o.parameters.push_back(p.detach().clone());
    } catch (const std::exception& e) {
      errors[static_cast<std::size_t>(r)] = e.what();
    }
  };
  std::vector<std::thread> threads;
  for (int r = 0; r < world; ++r)
    threads.emplace_back(run, r);
  for (auto& t : threads)
    t.join();
  for (int r = 0; r < world; ++r)
    EXPECT_EQ(errors[static_cast<std::size_t>(r)], "") << "rank " << r;
  return out;
}

double max_diff(const std::vector<torch::Tensor>& a, const std::vector<torch::Tensor>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    d = std::max(d, (a[i] - b[i]).abs().max().item<double>());
  return d;
}

}  // namespace

TEST(DataParallel, RanksTakeTheStepsOfOneProcessOnTheWholeBatch) {
  zoo::test::TempDir one_dir, many_dir;
  const auto one = train(1, one_dir.path);
  ASSERT_EQ(one[0].parameters.size(), 2u);
  for (int world : {2, 3}) {
    zoo::test::TempDir dir;
    const auto ranks = train(world, dir.path);
    for (int r = 0; r < world; ++r) {
      const auto& mine = ranks[static_cast<std::size_t>(r)];
      ASSERT_EQ(mine.parameters.size(), 2u) << "rank " << r;
      // Float sums in another order: a few ulps, not a different step.
      EXPECT_LT(max_diff(mine.parameters, one[0].parameters), 1e-6)
          << world << " ranks, rank " << r;
      ASSERT_EQ(mine.result.epochs.size(), 3u);
      // Losses are float means of fewer windows per rank, of parameters a few
      // ulps apart: within 1e-5 relative.
      auto near = [](double a, double b) { return std::abs(a - b) <= 1e-5 * std::abs(b); };
      for (std::size_t e = 0; e < 3; ++e) {
        const auto &mine_e = mine.result.epochs[e], &one_e = one[0].result.epochs[e];
        EXPECT_TRUE(near(mine_e.train.at("total"), one_e.train.at("total")))
            << mine_e.train.at("total") << " vs " << one_e.train.at("total");
        EXPECT_TRUE(near(mine_e.val.at("mse"), one_e.val.at("mse")))
            << mine_e.val.at("mse") << " vs " << one_e.val.at("mse");
      }
    }
    // Rank 0 alone wrote the checkpoints, which load into one process.
    EXPECT_TRUE(std::filesystem::exists(dir.path / "last.pt"));
    zoo::test::TinyModel fresh;
    zoo::Trainer::load_model(fresh, dir.path / "last.pt", "h");
    EXPECT_LT(max_diff(fresh.module()->parameters(), ranks[0].parameters), 1e-12);
  }
  // The parameters moved at all (the comparison above is not of two zeros).
  EXPECT_GT(one[0].parameters[0].abs().max().item<double>(), 0.1);
}

TEST(DataParallel, AResumedRunGoesOnUnderAnotherWorldSize) {
  zoo::test::TempDir dir;
  const auto uninterrupted = train(1, dir.path);
  // Two epochs with two ranks, then the third in one process from last.pt.
  zoo::test::TempDir split;
  {
    auto o = options();
    at::set_num_threads(1);
    zoo::test::Source a(6, 3), b(6, 3), va(3, 4), vb(3, 4);
    const int port = zoo::test::free_port();
    std::string errors[2];
    auto run = [&](int r, zoo::test::Source& t, zoo::test::Source& v) {
      try {
        zoo::test::TinyModel model;
        o.epochs = 2;
        zoo::Trainer trainer(o, split.path, "h", nullptr, nullptr);
        zoo::ProcessGroup group(rank_env(r, 2, port), std::chrono::seconds(20));
        trainer.set_process_group(&group);
        trainer.fit(model, t, &v, false);
      } catch (const std::exception& e) {
        errors[r] = e.what();
      }
    };
    std::thread t0(run, 0, std::ref(a), std::ref(va)), t1(run, 1, std::ref(b), std::ref(vb));
    t0.join(), t1.join();
    ASSERT_EQ(errors[0] + errors[1], "");
  }
  zoo::test::TinyModel model;
  zoo::test::Source t(6, 3), v(3, 4);
  zoo::Trainer trainer(options(), split.path, "h", nullptr, nullptr);
  auto result = trainer.fit(model, t, &v, true);
  EXPECT_EQ(result.completed_epochs, 3);
  EXPECT_LT(max_diff(model.module()->parameters(), uninterrupted[0].parameters), 1e-6);
}

TEST(DataParallel, ARankThatCannotReachTheMasterFailsInOneLineWithinItsTimeout) {
  const auto start = std::chrono::steady_clock::now();
  const std::string e = error_of([&] {
    zoo::ProcessGroup group(rank_env(1, 2, zoo::test::free_port()),
                            std::chrono::milliseconds(1500));
  });
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_NE(e.find("rank 1 of 2: cannot join the process group at 127.0.0.1:"), std::string::npos)
      << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  EXPECT_LT(seconds, 15.0);
}

TEST(DataParallel, PeersOfARankThatIsGoneFailInOneLine) {
  const int port = zoo::test::free_port();
  std::string error;
  std::thread master([&] {
    zoo::ProcessGroup group(rank_env(0, 2, port), std::chrono::seconds(5));
    group.barrier();
    auto t = torch::ones({3});
    error = error_of([&] { group.all_reduce_sum(t); });  // rank 1 has left
  });
  {
    zoo::ProcessGroup group(rank_env(1, 2, port), std::chrono::seconds(5));
    group.barrier();
  }  // rank 1 leaves
  master.join();
  EXPECT_NE(error.find("rank 0 of 2: lost the other ranks"), std::string::npos) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
}

TEST(DataParallel, SumsOverRanks) {
  const int port = zoo::test::free_port();
  torch::Tensor seen[2];
  auto run = [&](int r) {
    zoo::ProcessGroup group(rank_env(r, 2, port), std::chrono::seconds(10));
    seen[r] = torch::full({4}, static_cast<double>(r + 1), torch::kDouble);
    group.all_reduce_sum(seen[r]);
  };
  std::thread a(run, 0), b(run, 1);
  a.join(), b.join();
  EXPECT_TRUE(torch::equal(seen[0], torch::full({4}, 3.0, torch::kDouble)));
  EXPECT_TRUE(torch::equal(seen[1], seen[0]));
}

// gather_bytes: rank 0 gets each rank's bytes in rank order, whatever
// their sizes (empty ones and zero bytes included); the others get nothing.
TEST(DataParallel, GatherBytesBringsEveryRanksBytesToRankZero) {
  const int port = zoo::test::free_port();
  const std::vector<std::string> sent{std::string("a\0b", 3), "", std::string(70000, 'z')};
  std::vector<std::string> got[3], empty_round;
  auto run = [&](int r) {
    zoo::ProcessGroup group(rank_env(r, 3, port), std::chrono::seconds(10));
    got[r] = group.gather_bytes(sent[static_cast<std::size_t>(r)]);
    if (r == 0)
      empty_round = group.gather_bytes("");
    else
      group.gather_bytes("");
  };
  std::thread a(run, 0), b(run, 1), c(run, 2);
  a.join(), b.join(), c.join();
  EXPECT_EQ(got[0], sent);
  EXPECT_TRUE(got[1].empty());
  EXPECT_TRUE(got[2].empty());
  EXPECT_EQ(empty_round, std::vector<std::string>(3, ""));
}

TEST(DataParallel, ShardsCoverEachBatchOnce) {
  for (int world : {1, 2, 3, 7})
    for (int64_t windows : {1, 4, 5, 64}) {
      int64_t next = 0;
      for (int r = 0; r < world; ++r) {
        auto s = zoo::shard_of(windows, r, world);
        EXPECT_EQ(s.begin, next);
        EXPECT_LE(s.end - s.begin, windows / world + 1);
        next = s.end;
      }
      EXPECT_EQ(next, windows);
    }
}

TEST(DataParallel, LauncherVariablesAreReadStrictly) {
  auto with = [](std::vector<std::pair<const char*, const char*>> vars) {
    for (const char* v :
         {"WORLD_SIZE", "RANK", "LOCAL_RANK", "MASTER_ADDR", "MASTER_PORT", "ZOO_DIST_TIMEOUT"})
      ::unsetenv(v);
    for (auto [k, v] : vars)
      ::setenv(k, v, 1);
    return error_of([] { zoo::DistributedEnv::from_environment(); });
  };
  EXPECT_EQ(with({}), "(no error)");
  EXPECT_FALSE(zoo::DistributedEnv::from_environment().distributed());
  EXPECT_EQ(with({{"WORLD_SIZE", "4"}, {"RANK", "3"}, {"MASTER_PORT", "1234"}}), "(no error)");
  auto env = zoo::DistributedEnv::from_environment();
  EXPECT_EQ(env.rank, 3);
  EXPECT_EQ(env.local_rank, 3);  // LOCAL_RANK defaults to RANK
  EXPECT_EQ(env.master_port, 1234);
  EXPECT_NE(
      with({{"WORLD_SIZE", "two"}}).find("environment variable WORLD_SIZE: expected an integer"),
      std::string::npos);
  EXPECT_NE(with({{"WORLD_SIZE", "2"}}).find("RANK: not set"), std::string::npos);
  EXPECT_NE(
      with({{"WORLD_SIZE", "2"}, {"RANK", "2"}}).find("RANK: expected an integer from 0 to 1"),
      std::string::npos);
  EXPECT_NE(with({{"WORLD_SIZE", "2"}, {"RANK", "0"}, {"MASTER_PORT", "70000"}})
                .find("MASTER_PORT: expected an integer from 1 to 65535, got \"70000\""),
            std::string::npos);
  EXPECT_NE(with({{"WORLD_SIZE", "0"}}).find("WORLD_SIZE"), std::string::npos);
  EXPECT_EQ(with({{"WORLD_SIZE", "2"}, {"RANK", "1"}, {"ZOO_DIST_TIMEOUT", "7"}}), "(no error)");
  EXPECT_EQ(zoo::DistributedEnv::from_environment().timeout_seconds, 7);
  EXPECT_NE(with({{"WORLD_SIZE", "2"}, {"RANK", "1"}, {"ZOO_DIST_TIMEOUT", "0"}})
                .find("ZOO_DIST_TIMEOUT: expected seconds from 1 to 86400, got \"0\""),
            std::string::npos);
  with({});
}
