// Optimizers and learning-rate schedules as registry kinds ([train.optimizer],
// [train.schedule]), and the training loop's hooks one at a time.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include <zoo/registry.h>
#include <zoo/train_hooks.h>
#include <zoo/trainer.h>

#include "test_util.h"
#include "tiny_training.h"

using zoo::test::error_of;
using zoo::test::Source;
using zoo::test::TinyModel;

namespace {

zoo::TrainOptions options_of(const std::string& train_toml) {
  return zoo::TrainOptions::from_config(
      zoo::Config::parse("[train]\n" + train_toml, "t.toml").table("train"));
}

std::string error_of_train(const std::string& train_toml) {
  return error_of([&] { options_of(train_toml); });
}

double factor(const zoo::TrainOptions& o, double progress, int64_t epochs,
              const std::vector<double>& scores = {}) {
  return o.schedule_or_default()->factor(progress, epochs, scores);
}

std::vector<double> lrs(const zoo::TrainResult& r) {
  std::vector<double> out;
  for (const auto& e : r.epochs)
    out.push_back(e.lr);
  return out;
}

}  // namespace

TEST(Schedules, StepIsTheLongStandingDecay) {
  const auto legacy = options_of("lr_decay = 0.5\nlr_step = 2\n");
  const auto table = options_of("[train.schedule]\nname = 'step'\ndecay = 0.5\nevery = 2\n");
  for (double p : {0.0, 0.5, 1.99, 2.0, 3.5, 4.0, 7.2}) {
    const double expected = std::pow(0.5, std::floor(std::floor(p) / 2));
    EXPECT_EQ(factor(legacy, p, 10), expected) << p;
    EXPECT_EQ(factor(table, p, 10), expected) << p;
  }
}

TEST(Schedules, CosineFallsHalfACosineAfterTheWarmup) {
  const auto o = options_of("[train.schedule]\nname = 'cosine'\nmin_factor = 0.1\n");
  EXPECT_DOUBLE_EQ(factor(o, 0, 10), 1.0);
  EXPECT_NEAR(factor(o, 5, 10), 0.55, 1e-12);
  EXPECT_NEAR(factor(o, 10, 10), 0.1, 1e-12);
  EXPECT_LT(factor(o, 7.5, 10), factor(o, 7.4, 10));  // step by step, not by epoch
  const auto warm =
      options_of("[train.schedule]\nname = 'cosine'\nwarmup_epochs = 2\nwarmup_start = 0.1\n");
  EXPECT_NEAR(factor(warm, 0, 12), 0.1, 1e-12);
  EXPECT_NEAR(factor(warm, 1, 12), 0.55, 1e-12);  // half-way up the ramp, cosine not begun
  EXPECT_NEAR(factor(warm, 2, 12), 1.0, 1e-12);
  EXPECT_NEAR(factor(warm, 7, 12), 0.5, 1e-12);  // half-way through the 10 cosine epochs
}

TEST(Schedules, PlateauDecaysWhenTheScoreStopsFalling) {
  const auto o = options_of("[train.schedule]\nname = 'plateau'\ndecay = 0.5\npatience = 1\n");
  EXPECT_EQ(factor(o, 3, 10, {3, 2, 2}), 1.0);        // one epoch without: within patience
  EXPECT_EQ(factor(o, 4, 10, {3, 2, 2, 2}), 0.5);     // two: decay
  EXPECT_EQ(factor(o, 5, 10, {3, 2, 2, 2, 2}), 0.5);  // the count starts again
  EXPECT_EQ(factor(o, 6, 10, {3, 2, 2, 2, 2, 2}), 0.25);
  EXPECT_EQ(factor(o, 6, 10, {3, 2, 2, 2, 1, 2}), 0.5);  // a new best resets the count
  const auto floor = options_of(
      "[train.schedule]\nname = 'plateau'\ndecay = 0.1\npatience = 0\nmin_factor = 0.05\n");
  EXPECT_EQ(factor(floor, 4, 10, {1, 1, 1, 1}), 0.05);
}

TEST(Schedules, NoneIsConstantAfterItsWarmup) {
  const auto o = options_of("[train.schedule]\nname = 'none'\nwarmup_epochs = 0.5\n");
  EXPECT_NEAR(factor(o, 0.25, 10), 0.001 + 0.999 * 0.5, 1e-12);
  EXPECT_EQ(factor(o, 0.5, 10), 1.0);
  EXPECT_EQ(factor(o, 9, 10), 1.0);
}

TEST(Optimizers, TablesAreCheckedInOneLineNamingTheKey) {
  EXPECT_EQ(error_of_train("[train.optimizer]\nname = 'adamm'\n"),
            "t.toml: train.optimizer.name: unknown optimizer 'adamm' (did you mean 'adam'? "
            "known: adam, adamw, sgd)");
  EXPECT_EQ(error_of_train("[train.optimizer]\nname = 'adam'\nbeta1 = 1.0\n"),
            "t.toml: train.optimizer.beta1: expected a number in (0, 1), got 1");
  EXPECT_EQ(error_of_train("[train.optimizer]\nname = 'sgd'\nnesterov = true\n"),
            "t.toml: train.optimizer.nesterov: Nesterov momentum needs momentum > 0");
  EXPECT_EQ(error_of_train("[train.schedule]\nname = 'cosine'\nwarmup = 1\n"),
            "t.toml: train.schedule.warmup: schedule 'cosine' has no key 'warmup' (its keys: "
            "min_factor, warmup_epochs, warmup_start)");
  EXPECT_EQ(error_of_train("[train.schedule]\nname = 'step'\ndecay = 1.5\n"),
            "t.toml: train.schedule.decay: expected a number at most 1, got 1.5");
  EXPECT_EQ(error_of_train("[train.schedule]\nname = 'none'\nwarmup_start = 2\n"),
            "t.toml: train.schedule.warmup_start: expected a number in (0, 1], got 2");
  EXPECT_EQ(error_of_train("lr_decay = 0.5\n[train.schedule]\nname = 'cosine'\n"),
            "t.toml: train.lr_decay: belongs to the default schedule; with [train.schedule] "
            "give it there (the step schedule's decay and every)");
  EXPECT_EQ(error_of_train("weight_decay = 0.1\n[train.optimizer]\nname = 'adamw'\n"),
            "t.toml: train.weight_decay: belongs to the default optimizer; with "
            "[train.optimizer] give it there (as weight_decay)");
  EXPECT_EQ(error_of_train("[train.schedule]\ndecay = 0.5\n"),
            "t.toml: train.schedule.name: missing, expected a string");
}

// A schedule table supersedes the lr_decay of a config it extends (in its
// own file the two contradict each other: refused above).
TEST(Optimizers, ATableSupersedesTheKeysOfAnExtendedConfig) {
  zoo::test::TempDir dir;
  {
    std::ofstream(dir.path / "parent.toml") << "[train]\nlr_decay = 0.5\nweight_decay = 0.1\n";
    std::ofstream(dir.path / "child.toml")
        << "extends = 'parent.toml'\n[train.schedule]\nname = 'cosine'\n"
           "[train.optimizer]\nname = 'sgd'\n";
  }
  const zoo::Config c = zoo::Config::load(dir.path / "child.toml");
  const zoo::TrainOptions o = zoo::TrainOptions::from_config(c.table("train"));
  EXPECT_NEAR(factor(o, 5, 10), 0.5, 1e-12);  // cosine, not 0.5 ^ 5
  c.check_unused();
}

// Every declared key of every built-in optimizer and schedule refuses a
// value of the wrong type, and each number key a negative one, naming it.
TEST(Optimizers, EveryDeclaredKeyRefusesBadValues) {
  zoo::Registries r;
  zoo::register_builtin_training(r);
  int cases = 0;
  auto check = [&](const auto& registry, const std::string& table) {
    for (const auto& [name, entry] : registry.entries()) {
      ASSERT_TRUE(entry.schema.declared()) << name;
      for (const zoo::KeySpec& key : entry.schema.keys()) {
        std::vector<std::string> values{"'text'"};
        if (key.type == zoo::KeyType::kNumber || key.type == zoo::KeyType::kInt)
          values.push_back("-1");
        for (const std::string& v : values) {
          const std::string message = error_of_train("[train." + table + "]\nname = '" + name +
                                                     "'\n" + key.name + " = " + v + "\n");
          EXPECT_EQ(message.find('\n'), std::string::npos) << message;
          EXPECT_NE(message.find("train." + table + "." + key.name + ":"), std::string::npos)
              << name << " " << key.name << " = " << v << ": " << message;
          ++cases;
        }
      }
    }
  };
  check(r.optimizers, "optimizer");
  check(r.schedules, "schedule");
  EXPECT_GT(cases, 20);
}

// The defaults are the tables' "adam" and "step": the same losses, bit for bit.
TEST(Optimizers, DefaultsEqualTheNamedAdamAndStep) {
  at::set_num_threads(1);
  auto train = [](const zoo::TrainOptions& o) {
    zoo::test::TempDir dir;
    torch::manual_seed(4);
    TinyModel model;
    Source source(5, 2);
    return zoo::Trainer(o, dir.path, "h", nullptr, nullptr).fit(model, source, nullptr, false);
  };
  zoo::TrainOptions legacy = options_of("epochs = 3\nlr = 0.2\nlr_decay = 0.7\n");
  zoo::TrainOptions named = options_of(
      "epochs = 3\nlr = 0.2\n[train.optimizer]\nname = 'adam'\n[train.schedule]\nname = "
      "'step'\ndecay = 0.7\n");
  const auto a = train(legacy), b = train(named);
  ASSERT_EQ(a.epochs.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_EQ(a.epochs[i].train.at("total"), b.epochs[i].train.at("total"));
  EXPECT_EQ(lrs(a), lrs(b));
}

// AdamW with a cosine schedule and warm-up learns, logs the scheduled rate,
// and a run interrupted half-way resumes to the straight run's numbers.
TEST(Optimizers, AdamwWithCosineTrainsAndResumesExactly) {
  at::set_num_threads(1);
  const zoo::TrainOptions o = options_of(
      "epochs = 4\nlr = 0.2\n[train.optimizer]\nname = 'adamw'\n[train.schedule]\nname = "
      "'cosine'\nwarmup_epochs = 1\n");
  zoo::test::TempDir straight_dir, split_dir;
  torch::manual_seed(5);
  TinyModel straight;
  Source s1(6, 1);
  const auto full =
      zoo::Trainer(o, straight_dir.path, "h", nullptr, nullptr).fit(straight, s1, nullptr, false);
  ASSERT_EQ(full.epochs.size(), 4u);
  EXPECT_LT(full.epochs.back().train.at("total"), 0.2 * full.epochs.front().train.at("total"));
  EXPECT_NEAR(full.epochs[0].lr, 0.2 * 0.001, 1e-12);  // the warm-up's start
  EXPECT_NEAR(full.epochs[1].lr, 0.2, 1e-12);          // the cosine's top
  EXPECT_NEAR(full.epochs[3].lr, 0.2 * 0.5 * (1 + std::cos(std::acos(-1.0) * 2 / 3)), 1e-12);

  torch::manual_seed(5);
  TinyModel model;
  Source s2(6, 1);
  s2.interrupt_epoch_ = 1, s2.interrupt_batch_ = 3;
  zoo::Trainer trainer(o, split_dir.path, "h", nullptr, nullptr);
  EXPECT_TRUE(trainer.fit(model, s2, nullptr, false).interrupted);
  zoo::InterruptGuard::clear();
  s2.interrupt_epoch_ = -1;
  torch::manual_seed(99);
  TinyModel resumed;
  const auto rest = trainer.fit(resumed, s2, nullptr, true);
  ASSERT_EQ(rest.epochs.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_EQ(rest.epochs[i].train.at("total"), full.epochs[i + 1].train.at("total"));
  for (std::size_t i = 0; i < 2; ++i)
    EXPECT_TRUE(
        torch::equal(resumed.module()->parameters()[i], straight.module()->parameters()[i]));
}

// ---- the hooks, one at a time ----------------------------------------------

namespace {

// A context over a tiny model, for calling one hook directly.
struct HookBench {
  TinyModel model;
  Source train{4, 1};
  zoo::TrainOptions options;
  zoo::TrainState state;
  std::unique_ptr<zoo::TrainStep> step;
  std::unique_ptr<zoo::TrainContext> c;
  explicit HookBench(zoo::TrainOptions o) : options(std::move(o)) {
    step = std::make_unique<zoo::TrainStep>(model, options);
    c = std::make_unique<zoo::TrainContext>(model, *step, train, nullptr, options, state);
  }
  double step_lr() { return step->optimizer().param_groups()[0].options().get_lr(); }
  // Ends epoch c->epoch with score `total`, as the loop does before after_epoch.
  zoo::EpochLog end_epoch(double total) {
    zoo::EpochLog e;
    e.epoch = c->epoch + 1;
    e.train["total"] = total;
    state.epoch = e.epoch;
    state.curve.push_back({e.epoch, total, std::nan(""), 0.0, 0.0});
    return e;
  }
};

}  // namespace

TEST(Hooks, LrScheduleSetsEachStepsRate) {
  HookBench h(options_of("lr = 0.1\n[train.schedule]\nname = 'cosine'\n"));
  h.options.epochs = 2;
  zoo::LrScheduleHook hook(h.options.schedule_or_default());
  h.c->epoch = 1, h.c->batch = 2;  // half-way through the second of two epochs
  hook.before_epoch(*h.c);
  EXPECT_NEAR(h.c->lr, 0.1 * 0.5, 1e-12);  // the epoch's start: half-way down
  hook.before_step(*h.c);
  EXPECT_NEAR(h.step_lr(), 0.1 * 0.5 * (1 + std::cos(std::acos(-1.0) * 0.75)), 1e-12);
}

TEST(Hooks, EarlyStoppingCountsEpochsWithoutImprovement) {
  zoo::TrainOptions o;
  o.epochs = 10, o.patience = 2, o.min_delta = 0.1;
  HookBench h(o);
  zoo::EarlyStoppingHook hook;
  const std::vector<double> scores{5.0, 4.0, 3.95, 3.92, 3.0};
  std::vector<bool> improved;
  for (std::size_t e = 0; e < scores.size() && !h.state.stopped; ++e) {
    h.c->epoch = static_cast<int64_t>(e);
    hook.before_epoch(*h.c);
    zoo::EpochLog entry = h.end_epoch(scores[e]);
    hook.after_epoch(*h.c, entry);
    improved.push_back(h.c->improved);
  }
  // 3.95 and 3.92 are within min_delta of 4.0: two epochs without, stop.
  EXPECT_EQ(improved, (std::vector<bool>{true, true, false, false}));
  EXPECT_TRUE(h.state.stopped);
  EXPECT_EQ(h.state.best_epoch, 2);
  EXPECT_EQ(h.state.best, 4.0);
  // A changed objective starts the choice afresh.
  h.c->objective_changed = true, h.c->epoch = 4;
  hook.before_epoch(*h.c);
  EXPECT_TRUE(std::isinf(h.state.best));
  EXPECT_EQ(h.state.best_epoch, 4);
}

TEST(Hooks, CheckpointWritesBestOnlyWhenImproved) {
  zoo::test::TempDir dir;
  HookBench h(zoo::TrainOptions{});
  zoo::CheckpointHook hook(dir.path, "hash");
  zoo::EpochLog entry = h.end_epoch(1.0);
  h.c->improved = false;
  hook.after_epoch(*h.c, entry);
  EXPECT_TRUE(std::filesystem::exists(dir.path / "last.pt"));
  EXPECT_FALSE(std::filesystem::exists(dir.path / "best.pt"));
  h.c->improved = true;
  hook.after_epoch(*h.c, entry);
  EXPECT_EQ(zoo::Trainer::inspect(dir.path / "best.pt").epochs, 1);
  h.c->leader = false;  // a data-parallel rank other than 0 writes nothing
  std::filesystem::remove(dir.path / "last.pt");
  hook.after_epoch(*h.c, entry);
  EXPECT_FALSE(std::filesystem::exists(dir.path / "last.pt"));
}

TEST(Hooks, LoggerWritesOneLinePerEpochAndTheStop) {
  std::ostringstream log;
  HookBench h(zoo::TrainOptions{});
  zoo::LoggerHook hook(nullptr, &log, "last.pt", false);
  hook.before_epoch(*h.c);
  zoo::EpochLog entry = h.end_epoch(0.5);
  entry.lr = 0.001, entry.seconds = 2.0, entry.windows_per_second = 8;
  h.c->improved = true;
  hook.after_epoch(*h.c, entry);
  EXPECT_EQ(log.str(), "epoch 1 lr=0.001 train total=0.5 | val - | 2.0s 8 windows/s | best\n");
  h.state.stopped = true, h.c->improved = false, h.c->without = 3;
  hook.after_epoch(*h.c, entry);
  EXPECT_NE(log.str().find("# early stop after epoch 1: 3 epochs without"), std::string::npos)
      << log.str();
}
